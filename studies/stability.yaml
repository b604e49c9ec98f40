# The hard-case stability suite at real size (issue #16). Not a campaign study: the
# cases are those of tests/stability (CTest label stability, at small size), run here at
# the paper's grain size and step by stability_suite, one section at a time:
#
#   build/release/tests/stability/stability_suite studies/stability.yaml --section impacts
#   (sections: impacts, beds, wheel, resume, dashpots; results in results/stability.md)
#
# Every case runs with the energy ledger on and is judged by the same checks
# (tests/stability/hard_cases.hpp): no guard failed (NaN, overlap, escape), the worst
# overlap below the guard, the ledger's residual within Verlet's bound at every step or
# sample, and, where nothing works on the scene, no energy gained.
threads: 2

# A grain of the paper's smallest size (4 mm) at 0.5 m/s onto a plane wall, a frozen
# grain and a member of a free clump 100 grains heavy, at 60-88 degrees from the normal
# (LAMMPS #5007), the paper's soil law (Table 2: near-zero damping, no rolling here) with
# each mu_c, with and without its cohesion (kc 5 kPa), at the paper's step.
impacts:
  targets: [plane, frozen_grain, clump_member]
  angles: [60, 64, 68, 72, 76, 80, 84, 86, 88]
  mu: [0.1, 0.25, 0.5, 0.75]
  cohesion: [false, true]
  radius: 0.002
  speed: 0.5
  dt: 3.0e-5

beds:
  # poured in the paper's 25 mm prism (9 grains a layer), settled and left 1e5 steps at
  # 0.95 of the allowed step (0.95 x 0.5 of the Rayleigh time) with the paper's damping
  resting_bed: {layers: 60, fraction: 0.95, settle_time: 8, steps: 100000}
  # ten times the paper's cohesion: clumps and bridges
  cohesive_pour: {layers: 60, kc_factor: 10, steps: 40000}

# Restitution dashpots too stiff for the step (results/stability.md; three of these are
# tests/stability/test_hard_dashpots.cpp): a 1 kg bar pushed at 30 N into two layers of
# 3 mm grains with restitution damping 0.3, at five steps (0.2 to 0.025 of the grains'
# Rayleigh time), with the dashpot guard off (.inf) and at its default bound (2).
dashpots: {force: 30, restitution: 0.3, dt: [2.0e-5, 1.0e-5, 7.0e-6, 5.0e-6, 2.5e-6], max_dashpot_rate: [.inf, 2.0]}

# The wheel cases: scenes as campaign reads them (campaign/scene/scene_file.hpp) on beds of
# the paper's 4-8 mm grains, its MER wheel at full resolution and its step; drop_gap
# (metres between the lowest grouser and the surface at the start) is the suite's own.
# The first case is also the one `--section resume` stops mid-impact and runs with every
# output on and off.
wheel:
  - name: MER wheel (8.155 kg) dropped 5 cm onto a settled bed
    drop_gap: 0.05
    scene:
      experiment: slip_drive
      wheel: &mer {type: mer, mass: 8.155 kg}
      bed: &flat {width: 0.2 m, length: 0.4 m, depth: 0.05 m}
      drive: {forward_speed: 0.05 m/s, slip: 0.2, rest: 0.15 s, ramp: 0.05 s, hold: 0.05 s, window: 0.05 s}
  - name: MER wheel at slip 0.9
    scene:
      experiment: slip_drive
      wheel: *mer
      bed: *flat
      drive: {forward_speed: 0.05 m/s, slip: 0.9, rest: 0.05 s, ramp: 0.05 s, hold: 0.15 s, window: 0.1 s}
  - name: MER wheel braked into a skid, slip -0.5
    scene:
      experiment: slip_drive
      wheel: *mer
      bed: *flat
      drive: {forward_speed: 0.05 m/s, slip: -0.5, rest: 0.05 s, ramp: 0.05 s, hold: 0.15 s, window: 0.1 s}
  - name: steepest profile (A 19.5 mm, 64.4 rad/m) at slip 0.55
    scene:
      experiment: rough_drive
      wheel: *mer
      bed: {width: 0.2 m, length: 0.4 m, depth: 0.05 m, amplitude: 19.5 mm, wavenumber: 64.4 rad/m}
      drive: {forward_speed: 0.1 m/s, slip: 0.55, rest: 0.05 s, ramp: 0.05 s, hold: 0.15 s, window: 0.1 s,
              min_periods: 0}
  - name: 50 kg MER wheel digging in at 3 rad/s
    scene:
      experiment: digging
      wheel: &heavy {type: mer, mass: 50 kg}
      bed: *flat
      drive: {spin: 3 rad/s, rest: 0.05 s, ramp: 0.05 s, hold: 0.15 s, window: 0.1 s}
  - name: the paper's 11 kg digging wheel on a 2 cm bed, grains pinched against the frozen band
    scene:
      experiment: digging
      wheel: {type: mer, mass: 11 kg}
      bed: &thin {width: 0.2 m, length: 0.4 m, depth: 0.02 m}
      drive: {spin: 1 rad/s, rest: 0.05 s, ramp: 0.1 s, hold: 0.2 s, window: 0.1 s}
  - name: 50 kg MER wheel digging into the 2 cm bed (beyond the small suite)
    scene:
      experiment: digging
      wheel: *heavy
      bed: *thin
      drive: {spin: 3 rad/s, rest: 0.05 s, ramp: 0.05 s, hold: 0.15 s, window: 0.1 s}
