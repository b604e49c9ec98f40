# Reduced rough-terrain drive (PAPER.md Table 6 shrunk): MER wheel, 8.155 kg, 0.1 m/s,
# slip 0.3, over z = 6.5 mm sin(64.4 x) (the paper's lowest amplitude and highest
# wavenumber: period 0.0976 m, about 1 s), the paper's 4-8 mm grains, a 0.22 m x
# 0.55 m x 0.05 m bed, hold 2.2 s, averaged over two whole periods.
#   build/release/campaign/campaign run-one studies/scenes/reduced_rough_drive.yaml
experiment: rough_drive
wheel: {type: mer}
bed: {width: 0.22, length: 0.55, depth: 0.05, amplitude: 0.0065, wavenumber: 64.4}
drive: {forward_speed: 0.1, slip: 0.3, rest: 0.2, ramp: 0.2, hold: 2.2, window: 2.0, dt: 3.0e-5}
