# Paper simulation 4 with a noisy pose: the controller sees x, y with σ = 1 cm and θ with σ = 0.005 rad
# (Gaussian, drawn from the scenario's seed). The metrics use the true pose; the run is reproducible.
name: sensor-noise
vehicle: omni3
start: [15.0, 10.0, 3.0]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 1.5
  gains: [8, 10, 10]
  penalty: {c: 10, epsilon: 1.0}
obstacles:
  - {center: [12.0, 6.0], radius: 0.5}
  - {center: [6.0, 5.5], radius: 0.5}
  - {center: [9.0, 10.0], radius: 1.5}
simulation: {mode: physics, duration: 25.0}
tolerance: {position: 0.03, heading: 0.03}
noise: {position: 0.01, heading: 0.005}
seed: 7
expect: {reach_goal: true, collision_free: true}
