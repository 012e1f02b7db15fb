# Two vehicles swap places: omni3 'a' from the left, omni4 'b' from the right, 1 m apart sideways, each with law
# (11) (lambda = (8, 10, 10), c = 10, epsilon = 1 m) at its own rate (a at 100 Hz, b at 50 Hz). Each sees the other
# as a moving disc holding its outline (radius 1 m), within epsilon, and turns aside; both reach their goals, and
# their outlines keep apart (min_vehicle_clearance in metrics.json; README "Several vehicles" has the figures).
name: vehicles-swap
vehicles:
  - name: a
    vehicle: omni3
    start: [-6.0, 0.5, 0.0]
    goal: [6.0, 0.5, 0.0]
    controller: {gains: [8, 10, 10], penalty: {c: 10, epsilon: 1.0}}
  - name: b
    vehicle: omni4
    start: [6.0, -0.5, 0.0]
    goal: [-6.0, -0.5, 0.0]
    controller: {gains: [8, 10, 10], penalty: {c: 10, epsilon: 1.0}, rate: 50.0}  # [Hz]
simulation: {mode: both, duration: 20.0}
