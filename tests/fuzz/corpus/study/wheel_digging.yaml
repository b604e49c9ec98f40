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
    # Kept after the accuracy-cost ladder (results/accuracy_cost.md): sinkage is the
    # quantity that needs the finer grains (the 2x level sank 6-7 mm less than the
    # paper-size level on the drives), so the digging sinkage here is likely low by
    # that much; the paper's preset is 2 core-hours (`campaign plan --preset paper`).
    # Laptop size (about 10 min on 2 threads), chosen from measured runs: the paper's whole
    # schedule, bed width and depth (the wheel sinks 74 mm in 11 s on these grains:
    # a 0.1 m bed leaves too little free soil under it), a 0.5 m long bed, 8-16 mm grains,
    # the paper's wheel resolution. dt = 3e-5 s: at 6e-5 s the P controller's steady spin
    # error was 2.5 %, over the 2 % tolerance (1.2 % at 3e-5 s).
    bed: {length: 0.5 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  smoke:
    wheel: {member_scale: 3}
    bed: {width: 0.2 m, length: 0.3 m, depth: 0.04 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {rest: 0.05 s, ramp: 0.05 s, hold: 0.3 s, window: 0.2 s, dt: 6e-5 s, report_times: [0.2 s, 0.4 s]}
