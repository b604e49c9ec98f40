# Smooth-soil slip sweep (PAPER.md §6, Table 4): the Ding wheel at slips -0.025 to
# 0.575 in steps of 0.1 on flat soil: 7 runs (the paper's Fig. 5).
#   campaign run studies/smooth_slip_sweep.yaml
#   campaign export studies/smooth_slip_sweep.yaml --table slip-curve
study: smooth_slip_sweep
description: Ding wheel, slip sweep on smooth soil (Smith & Peng 2013, Table 4; Fig. 5).
scene:
  # Table 4 exactly: this is also the paper preset
  experiment: slip_drive
  wheel: {type: ding, mass: 8.155 kg}
  bed: {width: 0.3 m, length: 0.75 m, depth: 0.15 m, min_diameter: 4 mm, max_diameter: 8 mm}
  drive: {forward_speed: 0.01 m/s, rest: 0.5 s, ramp: 0.5 s, hold: 15 s, window: 5 s, dt: 3e-5 s}
default_preset: default
presets:
  paper: {}
  default:
    # Laptop size (a few minutes on 2 cores): 8-16 mm grains at dt = 6e-5 s, a 0.25 m x
    # 0.5 m x 0.05 m bed, wheel members at twice the paper's spacing. The forward speed
    # is 0.05 m/s, not the paper's 0.01: at 0.01 m/s grain-scale jolts on these coarse
    # grains push the held speed 2.4 % off (measured), past the 2 % tracking tolerance,
    # and a 16 s run costs 5x more.
    wheel: {member_scale: 2}
    bed: {width: 0.25 m, length: 0.5 m, depth: 0.05 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {forward_speed: 0.05 m/s, rest: 0.2 s, ramp: 0.3 s, hold: 2.5 s, window: 2 s, dt: 6e-5 s}
  smoke:
    wheel: {member_scale: 3}
    bed: {width: 0.2 m, length: 0.35 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    # the tool working end to end in seconds: no physics is converged here
    drive: {forward_speed: 0.05 m/s, rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, dt: 6e-5 s,
            slip_tolerance: 0.1, speed_tolerance: 0.1}
matrix:
  product:
    drive.slip: [-0.025, 0.075, 0.175, 0.275, 0.375, 0.475, 0.575]
