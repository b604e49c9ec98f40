# bad input: report
study: bad_report
scene:
  experiment: digging
  wheel: {type: mer}
  bed: {width: 0.2 m, length: 0.35 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {rest: 0.05 s, ramp: 0.05 s, hold: 0.3 s, window: 0.2 s, dt: 6e-5 s, report_times: [0.2 s, 40 s]}
