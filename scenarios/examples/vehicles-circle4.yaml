# Expected failure: four omni3 vehicles on a circle of radius 6 m cross through its centre to the opposite point,
# each with law (11) (lambda = (8, 10, 10), c = 500, epsilon = 1 m), each seeing the other three as moving discs.
# The scene is symmetric under a quarter turn, and so is the twin: the four meet at the centre and stop there for
# good, each held by its neighbours' discs (stalled: deadlock, in every kinematic block of metrics.json). The
# physics breaks the symmetry (the contacts' last bits) and the vehicles squeeze past one another to their goals,
# but their rollers touch (collided, with the sides' outlines still apart: the constraints ignore the wheels, as in
# wheel-contact.yaml). On a knife edge: which vehicle yields first, and when, depends on the CPU and the MuJoCo
# build; the twin's deadlock does not. README "Several vehicles" has the figures.
name: vehicles-circle4
vehicles:
  - {name: east, vehicle: omni3, start: [6.0, 0.0, 3.1416], goal: [-6.0, 0.0, 3.1416], controller: &law11 {gains: [8, 10, 10], penalty: {c: 500, epsilon: 1.0}}}
  - {name: north, vehicle: omni3, start: [0.0, 6.0, -1.5708], goal: [0.0, -6.0, -1.5708], controller: *law11}
  - {name: west, vehicle: omni3, start: [-6.0, 0.0, 0.0], goal: [6.0, 0.0, 0.0], controller: *law11}
  - {name: south, vehicle: omni3, start: [0.0, -6.0, 1.5708], goal: [0.0, 6.0, 1.5708], controller: *law11}
simulation: {mode: both, duration: 30.0}
