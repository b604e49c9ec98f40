# A one-minute smoke run of the smooth-soil slip drive (PAPER.md Table 4), shrunk:
# grains 8-16 mm (twice the paper's), a 0.2 m x 0.4 m x 0.04 m bed, the MER wheel at
# a third of its member resolution, 0.2 s of hold. Physics is not converged at this
# size; it shows the tool working end to end.
#   build/release/campaign/campaign run-one studies/scenes/smoke_slip_drive.yaml
experiment: slip_drive
wheel: {type: mer, member_scale: 3}
bed:
  width: 0.2
  length: 0.4
  depth: 0.04
  min_diameter: 0.008
  max_diameter: 0.016
  block_side: 0.05
drive:
  forward_speed: 0.05
  slip: 0.3
  rest: 0.2
  ramp: 0.1
  hold: 0.3
  window: 0.2
  dt: 6.0e-5
