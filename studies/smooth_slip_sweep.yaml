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
    # Kept after the accuracy-cost ladder (results/accuracy_cost.md, MER wheel): at these
    # grains torque and sinkage trends hold but the drawbar pull level is several newtons
    # high (flat MER at slip 0.3: +4.9 +- 1.9 N against paper-size grains), so read this
    # sweep's drawbar pull as a curve's shape; the ladder did not run the Ding wheel.
    # Laptop size (about 10 min on 2 cores), chosen from measured runs: 8-16 mm grains at
    # dt = 6e-5 s (0.45 of their Rayleigh limit, as the paper's 3e-5 s is of 4-8 mm), a
    # 0.3 m x 0.75 m x 0.1 m bed, the paper's wheel resolution, 6 s of hold averaged over
    # the last 4 s. The forward speed is 0.05 m/s, not the paper's 0.01: a P controller
    # holds the speed within dt x force / mass, and at 0.01 m/s on these grains that was
    # 2.4 % off and the slip 0.277 for 0.3 (measured): past the tolerances. Halving dt
    # would halve the error at twice the cost; the paper's speed belongs to its preset.
    wheel: {member_scale: 1}
    bed: {width: 0.3 m, length: 0.75 m, depth: 0.1 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {forward_speed: 0.05 m/s, rest: 0.3 s, ramp: 0.5 s, hold: 6 s, window: 4 s, dt: 6e-5 s}
  frontier:
    # The sweep at the finest level this machine runs in an hour (issue #15): the paper's
    # grains, wheel and dt (Table 4) in a 40 mm top layer over grains twice their size,
    # 0.15 m deep. On the accuracy-cost ladder this bed read drawbar pull within
    # 0.5 +- 0.6 N and torque 0.18 +- 0.05 N m low of the one-resolution paper bed (flat
    # MER, slip 0.3; results/two_resolution_beds.md). The forward speed is 5x the paper's,
    # so that the paper's 0.15 m of travel in the hold takes 3 s, not 15 s; averages over
    # the last 2 s (0.1 m). The bed is just long enough for that travel.
    bed: {length: auto, fine_layer: 40 mm, coarse_scale: 2}
    drive: {forward_speed: 0.05 m/s, rest: 0.2 s, ramp: 0.5 s, hold: 3 s, window: 2 s}
  smoke:
    wheel: {member_scale: 3}
    bed: {width: 0.2 m, length: 0.35 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    # the tool working end to end in seconds: no physics is converged here
    drive: {forward_speed: 0.05 m/s, rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, dt: 6e-5 s,
            slip_tolerance: 0.1, speed_tolerance: 0.1}
matrix:
  product:
    drive.slip: [-0.025, 0.075, 0.175, 0.275, 0.375, 0.475, 0.575]
