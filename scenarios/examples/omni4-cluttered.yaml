# The four-wheel platform (law (11) with K = (JᵀJ)⁻¹Jᵀ) among the three circles of paper simulation 4.
# Not in the paper: the square platform (d = 1 m, side √2 m) with the same gains and penalty.
name: omni4-cluttered
vehicle: omni4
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
simulation: {mode: both, duration: 25.0}
expect: {reach_goal: true, collision_free: true}
