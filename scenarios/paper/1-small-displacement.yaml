# Paper simulation 1 (Galicki 2009, section 4, Figs. 2-8): constraint-free, small displacement.
# Law (7) on the three-wheel platform. From the text: q0 = (1, 1, 0.5), q_f = 0, λ = diag(33, 12, 40),
# u_max = 1.5 (rim speed [m/s]; the paper's unit-radius wheels), d = 1 m, side √3 m.
# The paper reports accurate positioning with near bang-bang controls (a "rollcw" trajectory).
name: paper-1-small-displacement
vehicle: omni3
start: [1.0, 1.0, 0.5]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 1.5
  gains: [33, 12, 40]
  rate: 100
simulation: {mode: both, duration: 20.0, timestep: 0.002}
tolerance: {position: 0.02, heading: 0.02}
expect: {reach_goal: true, collision_free: true}
