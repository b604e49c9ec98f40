# bad input: a scene file
experiment: slip_drive
wheel: {type: ding}
bed: {width: 0.2 m, length: 0.35 m, depth: 0.08 m, grain_scale: 2, fine_layer: 50 mm}
drive: {forward_speed: 0.05 m/s, slip: 0.2, rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, dt_fraction: 0.45}
