# Reduced wheel digging (PAPER.md Table 5 shrunk): MER wheel, 11 kg, x locked, the
# paper's 4-8 mm grains, a 0.22 m x 0.3 m x 0.06 m bed, spin ramped 0 -> 0.3 rad/s over
# 0.3 s after 0.3 s of rest, held 2 s (paper 10 s).
#   build/release/campaign/campaign run-one studies/scenes/reduced_digging.yaml
experiment: digging
wheel: {type: mer, mass: 11.0}
bed: {width: 0.22, length: 0.3, depth: 0.06}
drive: {spin: 0.3, rest: 0.3, ramp: 0.3, hold: 2.0, window: 1.0, dt: 3.0e-5, report_times: [0.6, 1.0, 1.6, 2.6]}
