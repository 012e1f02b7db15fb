# The Summit XL Steel mecanum model of JunHeonYoon/mujoco_mecanum (models/summit_xls, written by others: 4 wheels of
# 12 sphere rollers whose axes are 60.8° off the wheel plane), law (7) in free space. The wheel matrix is read per
# wheel from the model, rows (1, ±1.788, ±0.602 m); its wheels are limited to 10 N·m (2.1 m/s² for 151 kg):
# u_max 0.5 m/s, and λ_y three times λ_x for the weaker lateral drive (W⁺ gives y 1/1.788 of x).
name: summit-xls-free
vehicle: summit_xls
start: [2.0, 1.5, 1.5]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 0.5
  gains: [10, 30, 10]
simulation: {mode: both, duration: 25.0}
expect: {reach_goal: true, collision_free: true}
