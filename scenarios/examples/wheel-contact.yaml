# Expected failure that only the physical platform shows: the paper's constraints measure the triangle's
# sides and ignore the wheels ("negligibly small"), but a 0.1 m omniwheel at each vertex sticks out of the
# triangle by about 9 cm. With the second circle of paper simulation 4 at radius 1.0 m the sides stay 7 cm
# clear in the twin, and a roller of wheel 3 touches the circle in physics.
name: wheel-contact
vehicle: omni3
start: [15.0, 10.0, 3.0]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 1.5
  gains: [8, 10, 10]
  penalty: {c: 10, epsilon: 1.0}
obstacles:
  - {center: [12.0, 6.0], radius: 0.5}
  - {center: [6.0, 5.5], radius: 1.0}
  - {center: [9.0, 10.0], radius: 1.5}
simulation: {mode: physics, duration: 25.0}
expect: {reach_goal: true, collision_free: false}
