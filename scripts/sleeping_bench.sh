#!/usr/bin/env bash
# Sleeping-soil benchmark (results/sleeping_soil.md): the rough drive of
# studies/scenes/sleeping/ at bed lengths 0.75, 1.5 and 2.5 m, sleeping off and on (the
# cost), then 6.7 s on the 2.5 m bed, off and on (the means, on a window three times as
# long), one thread each, one after another. Prints one row per run from the run logs.
#   scripts/sleeping_bench.sh [BIN] [WORK]         # runs what has no finished log, then the table
#   SCENES="rough_0.75m_sleep_on" scripts/sleeping_bench.sh   # a subset
# BIN defaults to build/release/campaign/campaign (copy it first if you rebuild meanwhile),
# WORK to build/bench (bed cache, run folders, logs).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/release/campaign/campaign}
work=${2:-$here/build/bench}
scenes=${SCENES:-$(for l in 0.75 1.5 2.5; do for s in off on; do echo "rough_${l}m_sleep_$s"; done; done
                   echo rough_2.5m_long_sleep_off rough_2.5m_long_sleep_on)}
mkdir -p "$work/logs"
for name in $scenes; do
  log=$work/logs/$name.log
  # done, or still running (a log gets its second '#' line when its run ends): a table
  # printed meanwhile must not start the run again; delete a killed run's log to redo it
  [ -s "$log" ] && { grep -q '^tracking' "$log" || [ "$(grep -c '^# ' "$log")" -lt 2 ]; } && continue
  { echo "# $(date -Is) load: $(uptime)"; } > "$log"
  OMP_NUM_THREADS=1 nice -n 10 "$bin" run-one "$here/studies/scenes/sleeping/$name.yaml" -j 1 \
    --out "$work/runs" --bed-cache "$work/beds" >> "$log" 2>&1 || true
  echo "# $(date -Is) load: $(uptime)" >> "$log"
done
# the table: spheres, wall and CPU seconds per simulated second, awake fraction, means +- SE
printf '%-26s %7s %8s %8s %7s %16s %16s %16s  %s\n' run soil wall/s cpu/s awake \
  "drawbar_N" "torque_Nm" "sinkage_mm" "load (1-min avg, start end)"
for name in $scenes; do
  log=$work/logs/$name.log
  [ -s "$log" ] || continue
  awk -v name="$name" '
    /^# .*load average/ { split($0, a, "load average: "); split(a[2], b, ","); load = load " " b[1] }
    /^bed: / { soil = $2 - substr($4, 2) }
    /^simulated/ { for (i = 1; i <= NF; ++i) { if ($i == "wall") w = $(i+1); if ($i == "CPU") c = $(i+1) }
                   gsub(/[(]/, "", w); gsub(/[(]/, "", c) }
    /^sleeping:/ { awake = $5 }
    $1 == "drawbar_pull" { dp = sprintf("%7.2f +- %5.2f", $2, $3) }
    $1 == "torque" { tq = sprintf("%7.3f +- %5.3f", $2, $3) }
    $1 == "sinkage" { sk = sprintf("%7.2f +- %5.2f", 1000 * $2, 1000 * $3) }
    END { if (awake == "") awake = "1"
          printf "%-26s %7d %8.1f %8.1f %7.3f %16s %16s %16s %s\n", name, soil, w, c, awake, dp, tq, sk, load }
  ' "$log"
done
