# Is one run's batch-means error too small? (issue #15) The accuracy-cost ladder's two
# scenes (studies/accuracy_cost.yaml) at the default presets' level (grains and wheel
# members 2x the paper's, bed 0.08 m deep, dt 0.45 Rayleigh times), each on 4 soil beds
# poured from different seeds. Replicate 0 is the ladder's own run (same id: done in
# results/campaign.db); replicates 1-3 are new beds.
#   campaign plan studies/replicates.yaml --db results/campaign.db
#   campaign run studies/replicates.yaml -j 2 -t 1 --db results/campaign.db
#   campaign export studies/replicates.yaml --table replicates --db results/campaign.db
# Preset `eight` runs 8 beds per point (replicates 0-3 are the 4 above): --preset eight.
# What it found: results/replicates.md.
study: replicates
description: >-
  The accuracy-cost ladder's flat MER drive at slip 0.30 and rough profile A 19.5 mm,
  ω_p 32.2 rad/m at slip 0.05, at the default level (2x grains and members, 0.08 m deep),
  on 4 beds of different seeds each: the spread between beds against one run's error.
scene:
  experiment: rough_drive
  wheel: {type: mer, mass: 8.155 kg, member_scale: 2}
  bed: {width: 0.3 m, length: auto, depth: 0.08 m, grain_scale: 2}
  drive: {forward_speed: 0.1 m/s, rest: 0.2 s, ramp: 0.2 s, periods: 2, lead_in: 0.3 s, hold: 2.3 s,
          window: 2 s, dt_fraction: 0.45, slip_tolerance: 0.02}
replicates: 4
presets:
  eight: {replicates: 8}
matrix:
  rows:
    - {bed.amplitude: 19.5 mm, bed.wavenumber: 32.2 rad/m, drive.slip: 0.05}
    - {drive.slip: 0.30}
