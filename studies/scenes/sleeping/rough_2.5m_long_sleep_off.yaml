# Sleeping-soil benchmark (results/sleeping_soil.md, scripts/sleeping_bench.sh): the rough
# drive at the rough_terrain default preset's size (MER wheel at member_scale 2, bed 0.3 m
# wide and 0.08 m deep of 8-16 mm grains) over A = 19.5 mm, omega_p = 32.2 rad/m at slip
# 0.05, 6.7 s on the 2.5 m bed with a 6 s window (three times the cost runs'), to compare
# the means, sleeping off.
experiment: rough_drive
wheel: {type: mer, mass: 8.155 kg, member_scale: 2}
bed: {width: 0.3 m, length: 2.5 m, depth: 0.08 m, amplitude: 19.5 mm, wavenumber: 32.2 rad/m,
      min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
drive: {forward_speed: 0.1 m/s, slip: 0.05, rest: 0.2 s, ramp: 0.2 s, hold: 6.3 s, window: 6 s,
        min_periods: 0, dt: 6e-5 s, slip_tolerance: 0.02}
sleep: {enabled: false}
outputs: {series: false}
