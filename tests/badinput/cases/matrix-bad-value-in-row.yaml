# bad input: row_value
study: bad_row_value
scene:
  experiment: slip_drive
  wheel: {type: ding}
  bed: {width: 0.2 m, length: 0.35 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05 m/s, slip: 0.2, rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, dt: 6e-5 s}
matrix:
  rows:
    - {drive.slip: 0.1}
    - {drive.slip: 0.2, drive.dt: 1 s}
