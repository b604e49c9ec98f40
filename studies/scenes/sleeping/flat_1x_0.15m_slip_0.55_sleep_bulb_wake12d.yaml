# Wake-region check at the paper's grains (results/sleeping_wake_region.md; issue #15's
# condition for sleeping in every preset): the flat MER drive with the paper's grains,
# wheel and 0.15 m deep bed (the accuracy-cost ladder's finest level), slip 0.55, the
# ladder's 2.7 s drive with its 2 s window. Sleeping off | on with the load bulb. This: bulb with the box grown 12 d (96 mm), three times the default: between 8 d (biased) and 16 d (unbiased, no saving)
experiment: rough_drive
wheel: {type: mer, mass: 8.155 kg, member_scale: 1}
bed: {width: 0.3 m, length: auto, depth: 0.15 m, grain_scale: 1}
drive: {forward_speed: 0.1 m/s, slip: 0.55, rest: 0.2 s, ramp: 0.2 s, hold: 2.3 s, window: 2 s,
        dt_fraction: 0.45, slip_tolerance: 0.02}
sleep: {enabled: true, wake_region: load_bulb, wake_distance: 96 mm}
outputs: {series: false}
