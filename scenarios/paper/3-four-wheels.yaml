# Paper simulation 3 (Figs. 16-20): simulation 2's task on the four-wheel platform, law (8) with
# K = (JᵀJ)⁻¹Jᵀ (erratum 3). Same q0 = (15, 10, 3), λ = diag(8, 10, 10), u_max = 1.5; the square platform
# has the same d = 1 m. The paper reports that the oscillation of u1 seen in #2 disappears.
name: paper-3-four-wheels
vehicle: omni4
start: [15.0, 10.0, 3.0]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 1.5
  gains: [8, 10, 10]
  rate: 100
simulation: {mode: both, duration: 20.0, timestep: 0.002}
tolerance: {position: 0.02, heading: 0.02}
expect: {reach_goal: true, collision_free: true}
