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
A 32-core node is projected as 32 such workers at this machine's per-core speed:

TAIL
for s in rough_terrain smooth_slip_sweep wheel_digging; do
  for j in 2 32; do
    echo '```'
    echo "\$ campaign plan studies/$s.yaml --preset paper --db results/campaign.db -j $j | tail -2"
    "$C" plan "studies/$s.yaml" --preset paper --db "$DB" -j "$j" | tail -2
    echo '```'
  done
done
