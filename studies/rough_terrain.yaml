# Rough terrain (PAPER.md §6, Table 6): the MER wheel at 0.1 m/s over z = A sin(ω_p x),
# 5 amplitudes x 4 wavenumbers x 3 slips, plus the flat control at each slip: 63 runs.
#   campaign plan studies/rough_terrain.yaml                 # what it would run and cost
#   campaign run studies/rough_terrain.yaml                  # the default preset
#   campaign run studies/rough_terrain.yaml --preset smoke   # about a minute
#   campaign export studies/rough_terrain.yaml --table percent-change
study: rough_terrain
description: >-
  MER wheel over sinusoidal profiles at slips 0.05, 0.30, 0.55 against flat controls
  (Smith & Peng 2013, Table 6; Figs. 9-13).
scene:
  # Table 6 exactly: this is also the paper preset
  experiment: rough_drive
  wheel: {type: mer, mass: 8.155 kg}
  bed: {width: 0.3 m, length: 2.5 m, depth: 0.15 m, min_diameter: 4 mm, max_diameter: 8 mm}
  drive: {forward_speed: 0.1 m/s, rest: 0.5 s, ramp: 0.5 s, hold: 19 s, dt: 3e-5 s}
default_preset: default
presets:
  paper: {}
  default:
    # Laptop size (about 40 min on 2 cores): grains twice the paper's (8-16 mm), so the
    # Rayleigh limit allows dt = 6e-5 s; a 0.25 m wide, 0.06 m deep bed just long enough
    # for the wheel's travel; wheel members at twice the paper's spacing; the window is
    # exactly two profile periods (PAPER.md §5's minimum) after 0.3 s of lead-in; the
    # flat controls average 2 s. Slip and speed hold within 0.01 and 2 % at this dt
    # (measured on the worst run, A 19.5 mm x 16.1 rad/m at slip 0.55).
    wheel: {member_scale: 2}
    bed: {width: 0.25 m, length: auto, depth: 0.06 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {rest: 0.2 s, ramp: 0.3 s, periods: 2, lead_in: 0.3 s, hold: 2.3 s, window: 2 s, dt: 6e-5 s}
  smoke:
    # the tool working end to end in about a minute: no physics is converged here
    wheel: {member_scale: 3}
    bed: {width: 0.2 m, length: 0.4 m, depth: 0.05 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, min_periods: 0, dt: 6e-5 s,
            slip_tolerance: 0.1, speed_tolerance: 0.1}
matrix:
  - product:
      bed.amplitude: [6.5 mm, 9.75 mm, 13 mm, 16.25 mm, 19.5 mm]
      bed.wavenumber: [16.1 rad/m, 32.2 rad/m, 48.3 rad/m, 64.4 rad/m]
      drive.slip: [0.05, 0.30, 0.55]
  - product:
      drive.slip: [0.05, 0.30, 0.55]   # the flat controls: the scene's bed is flat
