# Wheel digging (PAPER.md §6, Table 5): the MER wheel with its arm (11 kg), x locked,
# spun up to 0.3 rad/s and held; torque and sinkage against time (the paper's Fig. 7).
#   campaign run studies/wheel_digging.yaml
#   campaign export studies/wheel_digging.yaml --table series
study: wheel_digging
description: MER wheel digging in place at 0.3 rad/s (Smith & Peng 2013, Table 5; Fig. 7).
scene:
  # Table 5 exactly: this is also the paper preset
  experiment: digging
  wheel: {type: mer, mass: 11 kg}
  bed: {width: 0.3 m, length: 0.6 m, depth: 0.15 m, min_diameter: 4 mm, max_diameter: 8 mm}
  drive: {spin: 0.3 rad/s, rest: 0.5 s, ramp: 0.5 s, hold: 10 s, window: 5 s, dt: 3e-5 s,
          report_times: [1 s, 2 s, 4 s, 6 s, 8 s, 11 s]}
default_preset: default
presets:
  paper: {}
  default:
    # Laptop size (a few minutes on 2 cores): the paper's whole schedule (11 s) on 8-16 mm
    # grains at dt = 6e-5 s, a 0.25 m x 0.4 m bed 0.08 m deep (the wheel sinks ~60 mm in
    # 11 s at this grain size: measured), wheel members at twice the paper's spacing.
    wheel: {member_scale: 2}
    bed: {width: 0.25 m, length: 0.4 m, depth: 0.08 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {dt: 6e-5 s}
  smoke:
    wheel: {member_scale: 3}
    bed: {width: 0.2 m, length: 0.3 m, depth: 0.04 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {rest: 0.05 s, ramp: 0.05 s, hold: 0.3 s, window: 0.2 s, dt: 6e-5 s, report_times: [0.2 s, 0.4 s]}
