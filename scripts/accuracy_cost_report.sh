#!/bin/bash
# Writes results/accuracy_cost.md (and the figure results/figures/accuracy_cost/) from
# results/campaign.db after the fidelity ladder has run:
#   campaign run studies/accuracy_cost.yaml -j 2 -t 1 --db results/campaign.db
#   scripts/accuracy_cost_report.sh > results/accuracy_cost.md
set -euo pipefail
C=${CAMPAIGN:-build/release/campaign/campaign}
DB=${DB:-results/campaign.db}
cat <<'HEAD'
# What accuracy costs: the fidelity ladder

`studies/accuracy_cost.yaml` on the project's 2-core machine, 2 worker processes of one
thread each (`campaign run studies/accuracy_cost.yaml -j 2 -t 1 --db results/campaign.db`),
then `scripts/accuracy_cost_report.sh > results/accuracy_cost.md` (this file).

A level moves grain size, wheel member size and time step together (grains and members
`s` times the paper's, dt = 0.45 Rayleigh times, so dt = 3e-5 s × s) at a bed depth of
0.08 m or the paper's 0.15 m; everything else is the default presets'. Δ is the run
minus the finest run of its scene (paper grains, wheel, dt and depth) ± the standard
error of the difference (batch means of both windows); `~` marks a difference within
two standard errors of zero. core-h is the worker's CPU time: other load on the machine
(two helpers building and benchmarking shared it) does not inflate it as it does the
wall seconds.

## Table

```
campaign export studies/accuracy_cost.yaml --table accuracy-cost --db results/campaign.db
```

HEAD
"$C" export studies/accuracy_cost.yaml --table accuracy-cost --db "$DB"
cat <<'MID'

## What the table says (2026-12-13 run)

- **Drawbar pull is the quantity that needs resolution.** At slip 0.05 on the rough
  profile it goes −1.47 ± 1.62 N (the default preset's level, 2×, 0.08 m), −2.45 (2×,
  0.15 m), −7.75 (1.5×), −9.67 (1.25×) to −9.79 ± 1.01 N at the paper's grains; the
  paper reports −11.02 N on the flat bed at that slip. On the flat bed at slip 0.3 it
  falls from 15.4–19.7 N at 2× to 10.48 ± 0.51 N at 1× (paper: 8.56 N). Depth alone (2×,
  0.08 → 0.15 m) moves it by about 1 N at slip 0.05; grain size moves it by 8.
- **Torque and sinkage converge sooner.** From 2.5× on, torque is within 0.4 N m of the
  finest on the rough profile and sinkage within 2 SE from 1.5×; the 3× and 4× levels
  get every quantity wrong (sinkage by 13–24 mm): below 2.5× grains the bed no longer
  behaves like the paper's soil (at 4× a 0.08 m bed is three grains deep).
- **Cost goes as about s^-4.** From 0.001 core-h (4×) to 0.88 core-h (1×) for the 4.6 s
  rough run and 0.35 core-h for the 2.7 s flat one: a factor of 2 in grain size is a
  factor of about 16 in time (8 in spheres, 2 in steps).

## The two-resolution rows (2026-12-18 run)

The finest level again, on beds of the paper's grains over grains twice their size
(`1× on 2× below 40 mm`: the fine grains reach at least 40 mm under the troughs;
results/two_resolution_beds.md says how the beds are made and what their interface is
like). Same machine, two workers of one thread, a build sharing it for 8 of the 50
minutes (core-h is CPU time, which that barely inflates).

- **A 40 mm fine layer keeps drawbar pull**: within 0.08 ± 1.45 N (rough, slip 0.05) and
  0.51 ± 0.63 N (flat, slip 0.3) of the one-resolution bed.
- **It reads torque and sinkage a little low**: torque −0.170 ± 0.119 N m (rough, 1.4 SE)
  and −0.175 ± 0.052 N m (flat, 3.4 SE, −4.6 %); sinkage −1.4 mm (rough, within its
  error) and −2.4 mm (flat; a flat run's sinkage error is about 7× too small by
  results/replicates.md, so about 2 combined SE). The bed over a coarse base is a little
  firmer.
- **20 mm is too thin.** About one sinkage deep, it puts the coarse grains under the
  wheel: on the flat bed at slip 0.3 drawbar pull is 7.2 ± 0.9 N too high and sinkage
  4.9 mm too low. On the rough profile at slip 0.05, where the layer is thicker under the
  crests and the wheel sinks less, pull stays within 0.7 ± 1.4 N but torque is 0.26 ±
  0.13 N m low. So the fine layer must be about twice the sinkage deep.
- **What it saves is limited by the wheel.** The 40 mm bed has 42 % of the flat bed's
  spheres and 57 % of the rough one's, and costs 50 % (flat) and 79 % (rough) of the
  one-resolution run's CPU time. At the paper's size the wheel's 92,341 members cost as
  much as the soil they touch.
- **A thicker layer takes the torque back; a finer base does not do it cheaper.** Two
  more flat rows at slip 0.3 (run the same way, 2026-12-18, a sweep sharing the machine):
  60 mm of fine grains on 2× grains reads pull +0.12 ± 0.71 N, torque −0.067 ± 0.058 N m
  and sinkage −1.2 mm, every one within the fine level's noise, for 0.262 core-h (75 % of
  the one-resolution 0.349). 40 mm on grains 1.5× the paper's reads torque −0.005 ± 0.062
  N m but pull +2.05 ± 0.77 N (2.7 SE), for 0.214 core-h. So the layer should be about
  three sinkages (60 mm, 8–15 grains) deep, and then a flat run saves a quarter.

MID
cat <<'MID'
## Figure

```
campaign plot studies/accuracy_cost.yaml --figure accuracy-cost --db results/campaign.db --out results/figures/accuracy_cost
```

![accuracy-cost](figures/accuracy_cost/accuracy-cost.png)

MID
"$C" plot studies/accuracy_cost.yaml --figure accuracy-cost --db "$DB" --out results/figures/accuracy_cost >/dev/null
cat <<'TAIL'
## Projections to the paper's presets

`campaign plan` estimates a run's core-seconds as c N^α per step, N its soil spheres,
with c and α fitted (least squares in log-log) to every done run in the database, the
ladder's up to its finest level included; the wall time assumes one single-thread run per
worker (a campaign of many runs parallelises as processes, with no thread scaling loss).
A 32-core node is projected as 32 such workers at this machine's per-core speed (memory
is not the limit: 620 B per particle, results/engine_scaling.md, so a paper-size rough run
of 545,000 spheres and the 93,557-sphere wheel needs about 0.4 GB). The fitted exponent
(α ≈ 1.16) also carries the wheel's members, which grow with resolution along the ladder;
with α = 1 (throughput independent of size, as results/engine_scaling.md measures for the
bed alone) the paper's rough study would be about 20 % cheaper than projected here.

The rough study's `paper` preset is this ladder's finest level over all 63 points (the
paper's grains, wheel, depth and dt, the bed as long as the travel, means over two profile
periods; two of its runs are the ladder's, done); `table6` is Table 6's own scene, a
2.5 m bed and a 19 s hold: longer windows of the same quantities at about 15 times the cost.

TAIL
for sp in rough_terrain:fine rough_terrain:paper rough_terrain:table6 smooth_slip_sweep:paper wheel_digging:paper; do
  s=${sp%%:*} p=${sp##*:}
  for j in 2 32; do
    echo '```'
    echo "\$ campaign plan studies/$s.yaml --preset $p --db results/campaign.db -j $j | tail -1"
    "$C" plan "studies/$s.yaml" --preset "$p" --db "$DB" -j "$j" --work-dir /nonexistent | tail -1
    echo '```'
  done
done
