# Paper simulation 2 (Figs. 9-15): constraint-free, large displacement, three wheels, law (7).
# From the text: q0 = (15, 10, 3), q_f = 0, λ = diag(8, 10, 10), u_max = 1.5.
# The paper reports bang-bang controls on [0, 1.1] s, then u1 singular (it oscillates about zero while the
# platform translates), then a spin; metrics.json counts u1's sign changes after 1.1 s for comparison with #3.
name: paper-2-large-displacement
vehicle: omni3
start: [15.0, 10.0, 3.0]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 1.5
  gains: [8, 10, 10]
  rate: 100
simulation: {mode: both, duration: 20.0, timestep: 0.002}
tolerance: {position: 0.02, heading: 0.02}
expect: {reach_goal: true, collision_free: true}
