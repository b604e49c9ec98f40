# What accuracy costs in time (issue #6): one ladder of fidelity levels, from coarse
# grains in a shallow bed to the paper's grains, wheel and bed depth, for the two
# scenes where the paper's numbers matter most:
#   (a) the flat MER drive at slip 0.30 (the rough study's control),
#   (b) the rough profile A = 19.5 mm, ω_p = 32.2 rad/m at slip 0.05 (the paper's
#       largest changes).
#   campaign plan studies/accuracy_cost.yaml                   # runs, sizes, estimate
#   campaign run studies/accuracy_cost.yaml                    # about two hours on 2 cores
#   campaign export studies/accuracy_cost.yaml --table accuracy-cost
#
# A level is three knobs moved together:
#   bed.grain_scale s   the paper's 4-8 mm grains times s (material unchanged, Table 2)
#   wheel.member_scale  = s, so the wheel's members keep the paper's size ratio to grains
#   drive.dt_fraction   0.45 of the Rayleigh time at every level (the paper's 3e-5 s on
#                       4 mm grains), so dt grows with s and the integration error per
#                       contact stays the same
# and the bed depth, 0.08 m (the default presets) or the paper's 0.15 m. The cost of a
# level goes as s^-4 (s^-3 grains, s^-1 steps) times the depth. Everything else is held
# at the default presets' values: bed 0.3 m wide (the paper's), just long enough for the
# travel (bed.length: auto; the soil beyond the wheel's reach does not change what it
# measures), rest 0.2 s, ramp 0.2 s, a window of two profile periods after 0.3 s of
# lead-in (rough) or the last 2 s of a 2.3 s hold (flat), slip held within 0.02.
# The finest level is the paper's scene (grains, wheel, bed width and depth, dt 2.99e-5 s
# against its 3e-5 s) but for the bed's length, the 0.2 s rest and ramp (0.5 s each in
# the paper) and the window's duration.
study: accuracy_cost
description: >-
  Fidelity ladder (grain scale 4 to 1 with member scale and dt, bed depth 0.08 and 0.15 m)
  for the flat MER drive at slip 0.30 and the rough profile A 19.5 mm, ω_p 32.2 rad/m,
  slip 0.05: what each level costs and how far its means are from the finest.
scene:
  experiment: rough_drive
  wheel: {type: mer, mass: 8.155 kg}
  bed: {width: 0.3 m, length: auto, depth: 0.08 m}
  drive: {forward_speed: 0.1 m/s, rest: 0.2 s, ramp: 0.2 s, periods: 2, lead_in: 0.3 s, hold: 2.3 s,
          window: 2 s, dt_fraction: 0.45, slip_tolerance: 0.02}
default_preset: default
presets:
  default: {}
  smoke:
    # the ladder's machinery in seconds: two coarse levels of a short drive, no physics
    drive: {rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, periods: ~, min_periods: 0,
            slip_tolerance: 0.1, speed_tolerance: 0.1}
    bed: {width: 0.2 m, length: 0.4 m, depth: 0.05 m}
matrix:
  # the levels, finest first so that the longest runs start first (&levels: the same
  # list again for the flat scene)
  - set: {drive.slip: 0.05, bed.amplitude: 19.5 mm, bed.wavenumber: 32.2 rad/m}
    rows: &levels
      - {bed.grain_scale: 1,    wheel.member_scale: 1,    bed.depth: 0.15 m}
      - {bed.grain_scale: 1.25, wheel.member_scale: 1.25, bed.depth: 0.15 m}
      - {bed.grain_scale: 1.5,  wheel.member_scale: 1.5,  bed.depth: 0.15 m}
      - {bed.grain_scale: 2,    wheel.member_scale: 2,    bed.depth: 0.15 m}
      - {bed.grain_scale: 2,    wheel.member_scale: 2,    bed.depth: 0.08 m}
      - {bed.grain_scale: 2.5,  wheel.member_scale: 2.5,  bed.depth: 0.08 m}
      - {bed.grain_scale: 3,    wheel.member_scale: 3,    bed.depth: 0.08 m}
      - {bed.grain_scale: 4,    wheel.member_scale: 4,    bed.depth: 0.08 m}
  - rows: *levels
    set: {drive.slip: 0.30}
  # The frontier (issue #15): the finest level on two-resolution beds. The paper's grains
  # fill the top 40 mm under the profile's troughs (about twice the finest level's mean
  # sinkage of 18-21 mm, 8 grouser heights of 5 mm, 5-10 grain diameters) or 20 mm (about
  # the sinkage). Below them, grains twice their size (bed.coarse_scale 2) with the same
  # material and contact law: Hertz, sjkr and cdt are invariant under the scaling (forces
  # as the grain size squared, the rules of Thakur et al. 2015 and Feng & Owen 2014 hold
  # by themselves), so no parameter is rescaled (results/two_resolution_beds.md).
  - set: {drive.slip: 0.05, bed.amplitude: 19.5 mm, bed.wavenumber: 32.2 rad/m}
    rows: &frontier
      - {bed.grain_scale: 1, wheel.member_scale: 1, bed.depth: 0.15 m, bed.fine_layer: 40 mm, bed.coarse_scale: 2}
      - {bed.grain_scale: 1, wheel.member_scale: 1, bed.depth: 0.15 m, bed.fine_layer: 20 mm, bed.coarse_scale: 2}
  - rows: *frontier
    set: {drive.slip: 0.30}
  # Does the torque the 40 mm layer loses (0.18 N m on the flat scene) come back with a
  # thicker layer, or with a base closer to the paper's grains?
  - set: {drive.slip: 0.30}
    rows:
      - {bed.grain_scale: 1, wheel.member_scale: 1, bed.depth: 0.15 m, bed.fine_layer: 60 mm, bed.coarse_scale: 2}
      - {bed.grain_scale: 1, wheel.member_scale: 1, bed.depth: 0.15 m, bed.fine_layer: 40 mm, bed.coarse_scale: 1.5}
