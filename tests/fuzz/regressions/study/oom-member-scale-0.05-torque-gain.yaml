scene:
  experiment: slip_drive
  wheel: {type: mer, member_scale: 0.05}
  bed: {width: 0.2 m, length: 0.4 m, depth: 0.04 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05, slip: 0.3, rest: 0.2, ramp: 0.1, hold: 0.3, window: 0.2, dt: 6.0e-5, torque_gain: 1}
