# Rough terrain (PAPER.md §6, Table 6): the MER wheel at 0.1 m/s over z = A sin(ω_p x),
# 5 amplitudes x 4 wavenumbers x 3 slips, plus the flat control at each slip: 63 runs.
#   campaign plan studies/rough_terrain.yaml                 # what it would run and cost
#   campaign run studies/rough_terrain.yaml                  # the default preset
#   campaign run studies/rough_terrain.yaml --preset smoke   # about a minute
#   campaign plan studies/rough_terrain.yaml --preset paper  # the paper's grains: ~84 core-hours
#   campaign export studies/rough_terrain.yaml --table percent-change
study: rough_terrain
description: >-
  MER wheel over sinusoidal profiles at slips 0.05, 0.30, 0.55 against flat controls
  (Smith & Peng 2013, Table 6; Figs. 9-13).
scene:
  # Table 6 exactly: this is also the table6 preset
  experiment: rough_drive
  wheel: {type: mer, mass: 8.155 kg}
  bed: {width: 0.3 m, length: 2.5 m, depth: 0.15 m, min_diameter: 4 mm, max_diameter: 8 mm}
  drive: {forward_speed: 0.1 m/s, rest: 0.5 s, ramp: 0.5 s, hold: 19 s, dt: 3e-5 s}
default_preset: default
presets:
  table6: {}
  paper:
    # The paper's grains (4-8 mm), wheel (member_scale 1), bed width and depth (0.15 m)
    # and dt (0.45 Rayleigh times: 2.99e-5 s against Table 6's 3e-5 s), with the drive
    # every other preset uses: a bed just long enough for the travel, rest and ramp 0.2 s,
    # means over exactly two profile periods after 0.3 s of lead-in (the last 2 s of a
    # 2.3 s hold on flat soil). The soil beyond the wheel's reach and a window longer than
    # two periods do not change what a run measures; Table 6's 2.5 m bed and 19 s hold
    # cost 15x as much (table6: ~1,240 core-hours, this: ~84, `campaign plan --preset`).
    # This is the accuracy-cost ladder's finest level (studies/accuracy_cost.yaml): its
    # two scenes there are two of these 63 runs, with the same ids, and every other
    # preset's distance from the paper's grains is measured against them.
    bed: {width: 0.3 m, length: auto, depth: 0.15 m}
    drive: {rest: 0.2 s, ramp: 0.2 s, periods: 2, lead_in: 0.3 s, hold: 2.3 s, window: 2 s, dt: ~,
            dt_fraction: 0.45, slip_tolerance: 0.02}
  fine:
    # What the accuracy-cost ladder (studies/accuracy_cost.yaml, results/accuracy_cost.md)
    # says buys most per hour past the default: grains, members and dt 1.5x the paper's
    # (6-12 mm, dt 0.45 Rayleigh times) in the paper's 0.15 m deep bed. Against the finest
    # level (the paper's grains, wheel and depth) its drawbar pull is within 2.0 +- 1.5 N at
    # slip 0.05 on A 19.5 mm (default: 8.3 +- 1.9 N) and 6.1 +- 0.9 N on flat soil at slip
    # 0.3 (default 4.9 +- 1.9 N), torque within 0.01 / 0.54 N m, sinkage within 2 / 1 mm, at
    # about 7x the default's CPU time (0.149 vs 0.022 core-h for the rough run): an
    # estimated 11 core-hours for the study, a night on 2 cores (`campaign plan --preset fine`).
    wheel: {member_scale: 1.5}
    bed: {width: 0.3 m, length: auto, depth: 0.15 m, min_diameter: ~, max_diameter: ~, grain_scale: 1.5}
    drive: {rest: 0.2 s, ramp: 0.2 s, periods: 2, lead_in: 0.3 s, hold: 2.3 s, window: 2 s, dt: ~,
            dt_fraction: 0.45, slip_tolerance: 0.02}
  default:
    # Kept as the default after the accuracy-cost ladder (results/accuracy_cost.md): the
    # largest level whose 63 runs finish within the hour on 2 cores. It gets torque within
    # 0.15 N m and sinkage within 7 mm of the finest level, but drawbar pull 5-8 N high
    # (at slip 0.05 it reads -1.5 N against -9.8 N at the paper's grains and -11.0 N in the
    # paper); that is grain size, not depth (0.15 m deep at this size moved it by 1 N).
    # Laptop size, chosen from measured runs (1 thread each, 2026-12-12): grains twice the
    # paper's (8-16 mm), so the Rayleigh limit (6.66e-5 s) allows dt = 6e-5 s, the same
    # 0.45 of it as the paper's 3e-5 s on 4-8 mm; a bed 0.3 m wide (a 0.2 m bed put the
    # wheel's edges against the frozen side band: drawbar pull spiked to 2.2 kN) and
    # 0.08 m deep (5 large grains; flat drawbar pull at slip 0.05 fell from -0.1 N at
    # 0.06 m to -2.6 N at 0.08 m and -6.1 N at 0.1 m, paper -11.0 N: depth is the knob that
    # moves it most), just long enough for the travel; wheel members at twice the paper's
    # size, keeping its member-to-grain ratio (flat slip 0.3: 18.1 vs 16.6 N at full
    # resolution, within their errors). The window is exactly two profile periods (the
    # paper's minimum) after 0.3 s of lead-in; the flat controls average the last 2 s.
    # Tracking: every 1 ms sample of the slip within 0.02 (worst seen at this size 0.005;
    # narrower beds strayed to 0.013, so the margin keeps a jolt from failing a run).
    wheel: {member_scale: 2}
    bed: {width: 0.3 m, length: auto, depth: 0.08 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
    drive: {rest: 0.2 s, ramp: 0.2 s, periods: 2, lead_in: 0.3 s, hold: 2.3 s, window: 2 s, dt: 6e-5 s,
            slip_tolerance: 0.02}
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
