#!/bin/bash
# Writes results/default_presets.md from results/campaign.db: the three studies at their
# default presets, as `campaign run studies/<study>.yaml --db results/campaign.db` left them.
#   scripts/default_presets_report.sh > results/default_presets.md
set -euo pipefail
C=${CAMPAIGN:-build/release/campaign/campaign}
DB=${DB:-results/campaign.db}
q() { "$C" query --db "$DB" "$1" | sed '$d'; }
cat <<'HEAD'
# The three studies at their default presets

Run on the project's 2-core machine, 2 worker processes (digging: 1 worker × 2 threads):

```
build/release/campaign/campaign run studies/rough_terrain.yaml -j 2 -t 1 --db results/campaign.db
build/release/campaign/campaign run studies/smooth_slip_sweep.yaml -j 2 -t 1 --db results/campaign.db
build/release/campaign/campaign run studies/wheel_digging.yaml -j 1 -t 2 --db results/campaign.db
scripts/default_presets_report.sh > results/default_presets.md   # this file
```

The presets (grains 8–16 mm, twice the paper's; shallower, shorter beds; the sweep at
0.05 m/s) are explained value by value in the study files. They are not converged
against the paper's size; the accuracy–cost study will say how far they are.

## Cost

HEAD
echo '```'
q "SELECT m.study, COUNT(*) AS runs, SUM(r.status = 'done') AS done, ROUND(SUM(r.wall_seconds) / 60, 1) AS run_minutes, ROUND(MIN(r.wall_seconds)) AS min_s, ROUND(MAX(r.wall_seconds)) AS max_s, MAX(r.soil_particles) AS max_spheres, MAX(r.wheel_members) AS wheel_members, SUM(r.escaped_grains) AS grains_retired FROM study_runs m JOIN runs r ON r.id = m.run_id WHERE m.preset = 'default' AND m.study IN ('rough_terrain', 'smooth_slip_sweep', 'wheel_digging') GROUP BY m.study ORDER BY m.study"
echo '```'
cat <<'TXT'

`run_minutes` adds the runs' own wall times (they ran two at a time); the wall time of
each whole study is in the top-level README.

## Rough terrain (`studies/rough_terrain.yaml`, PAPER.md Table 6; Figs. 12b, 13b)

The flat controls (paper, flat MER at 0.1 m/s: −11.02 / 8.56 / 20.84 N and −1.17 / 3.45 / 5.17 N m):

```
TXT
q "SELECT slip, ROUND(held_slip, 4) AS held_slip, ROUND(drawbar_pull, 2) AS drawbar_pull_N, ROUND(drawbar_pull_se, 2) AS se, ROUND(torque, 3) AS torque_Nm, ROUND(torque_se, 3) AS se, ROUND(1000 * sinkage, 1) AS sinkage_mm FROM run_results WHERE study = 'rough_terrain' AND preset = 'default' AND amplitude = 0 ORDER BY slip"
cat <<'TXT'
```

At slip 0.05 the flat drawbar pull is −0.6 ± 0.7 N, indistinguishable from zero, so its
percent changes are meaningless (all marked ~): the change over |flat| divides by noise.

`campaign export studies/rough_terrain.yaml --table percent-change --db results/campaign.db`:
TXT
"$C" export studies/rough_terrain.yaml --table percent-change --db "$DB"
cat <<'TXT'

`campaign export studies/rough_terrain.yaml --table spread --db results/campaign.db`
(min, quartiles, max over each run's window; N and N m):

TXT
"$C" export studies/rough_terrain.yaml --table spread --db "$DB"
cat <<'TXT'

## Smooth-soil slip sweep (`studies/smooth_slip_sweep.yaml`, Table 4; Fig. 5)

`campaign export studies/smooth_slip_sweep.yaml --table slip-curve --db results/campaign.db`:

TXT
"$C" export studies/smooth_slip_sweep.yaml --table slip-curve --db "$DB"
cat <<'TXT'

## Wheel digging (`studies/wheel_digging.yaml`, Table 5; Fig. 7)

`campaign export studies/wheel_digging.yaml --table series --series-interval 0.5 --db results/campaign.db`
(means over each 0.5 s; the series files are in the run folder, not committed):

TXT
"$C" export studies/wheel_digging.yaml --table series --series-interval 0.5 --db "$DB"
echo
echo '```'
q "SELECT quantity, statistic, ROUND(value, 5) AS value FROM metrics x JOIN study_runs m ON m.run_id = x.run_id WHERE m.study = 'wheel_digging' AND m.preset = 'default' AND (statistic LIKE 'at %' OR (quantity IN ('torque', 'sinkage') AND statistic IN ('mean', 'std_error'))) ORDER BY quantity, statistic"
echo '```'
