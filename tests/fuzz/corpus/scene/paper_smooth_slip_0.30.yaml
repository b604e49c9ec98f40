# The paper's smooth-soil slip drive at slip 0.3 (PAPER.md §6, Table 4): Ding wheel,
# 8.155 kg, bed 300 x 750 x 150 mm of 4-8 mm grains, v_x = 0.01 m/s, rest 0.5 s,
# ramp 0.5 s, hold 15 s, dt 3e-5 s, averaged over the last 5 s. About 530,000 steps
# on ~180,000 spheres: days on a 2-core machine (see results/engine_benchmark.md).
experiment: slip_drive
wheel: {type: ding}
bed: {width: 0.3, length: 0.75, depth: 0.15}
drive: {forward_speed: 0.01, slip: 0.3, rest: 0.5, ramp: 0.5, hold: 15, window: 5, dt: 3.0e-5}
