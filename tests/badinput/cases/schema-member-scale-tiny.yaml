# bad input: a wheel of 400x the paper's members (37 million), with a torque gain whose bound needs its inertia
study: bad_member_scale
scene:
  experiment: slip_drive
  wheel: {type: mer, member_scale: 0.05}
  bed: {width: 0.2 m, length: 0.35 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05 m/s, slip: 0.2, rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, dt: 6e-5 s, torque_gain: 1}
