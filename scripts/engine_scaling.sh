#!/usr/bin/env bash
# Throughput of the real wheel-soil scene against its size (about 10,000 to 500,000
# soil spheres) and threads (1, 2): runs engine/bench/wheel_bench once per point and
# writes the table to results/engine_scaling.md. Run it on a quiet machine:
#   cmake --build --preset release --target wheel_bench && scripts/engine_scaling.sh
# STEPS=300 (default) timed steps per point; POINTS="scale:length ..." to choose sizes.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=build/release/engine/bench/wheel_bench
steps=${STEPS:-300}
points=${POINTS:-"2:0.3 2:0.6 1:0.3 1:0.6 1:1.2 1:2.5"}
out=${OUT:-results/engine_scaling.md}
[[ -x $bench ]] || { echo "engine_scaling: build $bench first (cmake --build --preset release --target wheel_bench)" >&2; exit 2; }
rows=()
for point in $points; do
  scale=${point%%:*} length=${point##*:}
  for threads in 1 2; do
    echo "engine_scaling: grain scale $scale, bed 0.3 x $length x 0.15 m, $threads thread(s), $steps steps" >&2
    text=$($bench --grain-scale "$scale" --length "$length" --threads "$threads" --steps "$steps")
    field() { awk -F': ' -v key="$1" '$1 == key { print $2 }' <<<"$text"; }
    rows+=("| $scale | $length | $(field 'soil spheres') | $(field 'wheel members') | $threads | $(field 'soil-sphere-steps/s') | $(field 'stages') | $(field 'peak memory') |")
  done
done
{
  echo "# Engine throughput on the wheel-soil scene (wheel_bench)"
  echo
  echo "The MER wheel (members at the grain scale) set on a flat bed 0.3 m wide and 0.15 m"
  echo "deep of the paper's soil (4-8 mm grains times the grain scale), driven at 0.1 m/s and"
  echo "slip 0.3 for $steps steps of 0.45 Rayleigh times. $(date -u +%Y-%m-%d), $(nproc) cores,"
  echo "commit $(git rev-parse --short HEAD), load before the run: $(cut -d' ' -f1-3 /proc/loadavg)."
  echo
  echo '```'
  echo "scripts/engine_scaling.sh   # STEPS=$steps POINTS=\"$points\""
  echo '```'
  echo
  echo "| grain scale | length (m) | soil spheres | wheel members | threads | soil-sphere-steps/s | share of the step | memory |"
  echo "|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} > "$out"
echo "engine_scaling: wrote $out" >&2
