# Law (10): paper simulation 2 with the terminal-attractor soft start ν̇ = -c1 (ν - 1)^(1/3), ν(0) = 0.
# u(0) = 0 instead of a full bang-bang step, and ν reaches 1 at t* = 1 / (c1 (1 - α)) = 0.75 s; the
# physical platform's wheels no longer start against their torque limit.
name: soft-start
vehicle: omni3
start: [15.0, 10.0, 3.0]
goal: [0.0, 0.0, 0.0]
controller:
  u_max: 1.5
  gains: [8, 10, 10]
  soft_start: {c1: 2.0, alpha: [1, 3]}
simulation: {mode: both, duration: 20.0}
expect: {reach_goal: true, collision_free: true}
