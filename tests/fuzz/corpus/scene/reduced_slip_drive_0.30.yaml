# Reduced smooth-soil slip drive (PAPER.md Table 4 shrunk): Ding wheel at full
# resolution, the paper's 4-8 mm grains, a 0.22 m x 0.4 m x 0.05 m bed, 0.05 m/s
# (paper 0.01), rest 0.2 s, ramp 0.2 s, hold 1.0 s, averaged over the last 0.6 s.
#   build/release/campaign/campaign run-one studies/scenes/reduced_slip_drive_0.30.yaml
experiment: slip_drive
wheel: {type: ding}
bed: {width: 0.22, length: 0.4, depth: 0.05}
drive: {forward_speed: 0.05, slip: 0.30, rest: 0.2, ramp: 0.2, hold: 1.0, window: 0.6, dt: 3.0e-5}
