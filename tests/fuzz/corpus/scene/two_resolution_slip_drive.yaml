# A slip drive on a two-resolution bed: 2x grains in the top 30 mm, 4x below.
experiment: slip_drive
wheel: {type: mer, member_scale: 2}
bed: {width: 0.3 m, length: auto, depth: 0.15 m, grain_scale: 2, fine_layer: 0.03 m, coarse_scale: 2}
drive: {forward_speed: 0.1 m/s, slip: 0.05, rest: 0.1 s, ramp: 0.1 s, hold: 0.3 s, window: 0.2 s, dt_fraction: 0.45}
outputs: {series: false}
