scene:
  experiment: slip_drive
  wheel: {type: mer, member_scale: 1}
  bed: {width: 0.2 m, length: 0.4 m, depth: 0.04 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05, slip: 0.3, rest: 0.2, ramp: 0.1, hold: 0.3, window: 0.2, dt: 6.0e-5, torque_gain: 1}
matrix:
  product: {drive.slip: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.10, 0.11, 0.12, 0.13, 0.14, 0.15, 0.16, 0.17, 0.18, 0.19, 0.20]}
