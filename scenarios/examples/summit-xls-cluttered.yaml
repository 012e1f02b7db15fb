# The Summit XL Steel mecanum model of summit-xls-free.yaml among paper simulation 4's three circles scaled by 1/2,
# law (11) with c from (14). The outline is the hull of the model's collision geoms (its chassis box and wheels).
name: summit-xls-cluttered
vehicle: summit_xls
start: [7.5, 5.0, 3.0]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 0.5
  gains: [10, 30, 10]
  penalty: {c: auto, epsilon: 0.5}
obstacles:
  - {center: [6.0, 3.0], radius: 0.25}
  - {center: [3.0, 2.75], radius: 0.25}
  - {center: [4.5, 5.0], radius: 0.75}
simulation: {mode: both, duration: 45.0}
expect: {reach_goal: true, collision_free: true}
