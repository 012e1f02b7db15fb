# Paper simulation 4 (Figs. 21-27): simulation 2's task among three circles, law (11).
# From the text: q0 = (15, 10, 3), λ = diag(8, 10, 10), ε = 1 m, c = 10 (below the bound (14), 1784 here:
# "mild movement" with "deep penetration of safety zones"), N = 9 constraints, centres (12, 6), (6, 5.5), (9, 10).
# ASSUMPTION (the radii were only in Fig. 1): radii 0.5, 0.5 and 1.5 m. Of the 27 combinations of
# {0.5, 1.0, 1.5} m (and 216 of {0.5..3} m) we tried in the twin, this one comes close to the text while the
# physical platform stays collision-free: the goal is reached; two sides of the first and third circle and all
# three of the second become active over the run (the paper: two each), at most 4 at once (the paper: at most
# N' = 6); the nearest side passes 0.17 m from a circle in the twin, 0.11 m in physics (the wheels stick out
# of the triangle by about 9 cm: with the second radius at 1.0 m the sides stay clear but a roller touches the
# circle, scenarios/examples/wheel-contact.yaml). NOT reproduced: the paper's "about 3 s" slower than #2.
# With c = 10 the penalty's gradient (2c(ε - c^j) ≤ 20 inside the zone) is an order of magnitude below λe
# (~100) far from the goal, so it bends the path without slowing it: +0.13 s here, and no radius in the
# searched grid gave more than +0.5 s without a collision.
# The paper sampled each side at 20 points; the twin uses exact distances (simulation.twin_field: sampled
# gives the paper's version, with chattering controls and the same path within millimetres).
name: paper-4-cluttered
vehicle: omni3
start: [15.0, 10.0, 3.0]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 1.5
  gains: [8, 10, 10]
  penalty: {c: 10, epsilon: 1.0}
  rate: 100
obstacles:
  - {center: [12.0, 6.0], radius: 0.5}
  - {center: [6.0, 5.5], radius: 0.5}
  - {center: [9.0, 10.0], radius: 1.5}
simulation: {mode: both, duration: 25.0, timestep: 0.002}
tolerance: {position: 0.02, heading: 0.02}
expect: {reach_goal: true, collision_free: true}
