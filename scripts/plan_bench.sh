#!/usr/bin/env bash
# scripts/plan_bench.sh [CAMPAIGN]: how study expansion scales: generates studies of
# 100, 1,000 and 10,000 runs (a product of slips and seeds on the smooth sweep's smoke
# scene) and prints the wall seconds and peak memory of `campaign plan` on each, and
# of a 10^6-run product, which is refused. A benchmark, not a test: timings vary
# with the machine's load.
set -euo pipefail
campaign=${1:-build/release/campaign/campaign}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
study() {  # study SLIPS SEEDS
  local slips seeds
  slips=$(python3 -c "print(', '.join('%.4f' % (0.5 * i / $1) for i in range($1)))")
  seeds=$(python3 -c "print(', '.join(str(i + 1) for i in range($2)))")
  cat <<YAML
study: plan_bench
scene:
  experiment: slip_drive
  wheel: {type: ding, member_scale: 3}
  bed: {width: 0.2 m, length: 0.35 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05 m/s, rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, dt: 6e-5 s}
matrix:
  product: {drive.slip: [$slips], bed.seed: [$seeds]}
YAML
}
for size in "10 10" "100 10" "100 100" "1000 1000"; do
  set -- $size
  study "$1" "$2" > "$work/study.yaml"
  /usr/bin/time -f "%e %M" -o "$work/time" "$campaign" plan "$work/study.yaml" --db "$work/none.db" \
    --work-dir "$work/w" > "$work/out" 2>&1 || true
  read -r seconds kb < <(tail -1 "$work/time")  # "Command exited with ..." may come first
  echo "$(( $1 * $2 )) runs: $seconds s, peak $(( kb / 1024 )) MB: $(tail -2 "$work/out" | head -1 | cut -c1-110)"
done
