# How robust is the four-vehicle crossing of scenarios/examples/vehicles-circle4.yaml? The east vehicle's start
# moved by up to 1 mm (uniform, 8 draws): in the twin the four still deadlock at the centre every time; on the
# physics the symmetry is already broken and they pass. Success = every vehicle at its goal with no contact.
#   omnisim sweep scenarios/campaigns/vehicles-circle4-starts.yaml -j 2    (results: campaigns/vehicles-circle4-starts/)
name: vehicles-circle4-starts
scenarios: [../examples/vehicles-circle4.yaml]
vary:
  vehicles.0.start.0: {uniform: [5.999, 6.001]}   # [m]
  vehicles.0.start.1: {uniform: [-0.001, 0.001]}  # [m]
samples: 8
seed: 0
