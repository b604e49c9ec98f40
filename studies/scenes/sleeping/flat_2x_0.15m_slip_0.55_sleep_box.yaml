# Wake-region check (results/sleeping_wake_region.md): the flat MER drive at the default
# preset's grains and members (2x the paper's) in the paper's 0.15 m deep bed, where the
# box's 4 d (64 mm) leaves the lower half of the bed asleep; slip 0.55, 4 s window.
# Sleeping: off | on with the box (wake_region: box) | on with the load bulb. This: box.
experiment: rough_drive
wheel: {type: mer, mass: 8.155 kg, member_scale: 2}
bed: {width: 0.3 m, length: auto, depth: 0.15 m, grain_scale: 2}
drive: {forward_speed: 0.1 m/s, slip: 0.55, rest: 0.2 s, ramp: 0.2 s, hold: 4.3 s, window: 4 s,
        dt_fraction: 0.45, slip_tolerance: 0.02}
sleep: {enabled: true}
outputs: {series: false}
