#!/usr/bin/env bash
# scripts/fuzz.sh SECONDS [TARGET...]: runs each libFuzzer target (default: all of
# study scene bed checkpoint) for SECONDS of fuzzing, one after the other, on one core,
# from its committed seed corpus (tests/fuzz/corpus/<target>). New interesting inputs
# go to build/fuzz/corpus/<target> (kept between runs), faults to
# build/fuzz/findings/<target>/ (copy each into tests/fuzz/regressions/<target>/ once
# fixed: the fuzz_replay tests run them in every build). -fork=1 with -ignore_crashes
# keeps a target fuzzing after a fault, so a run of SECONDS is SECONDS of fuzzing.
# Build first: cmake --preset fuzz && cmake --build --preset fuzz
# Prints one line per target: seconds, executions, faults found.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:?usage: scripts/fuzz.sh SECONDS [TARGET...]}
shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(study scene bed checkpoint)
for t in "${targets[@]}"; do
  bin=build/fuzz/tests/fuzz/fuzz_$t
  [ -x "$bin" ] || { echo "no $bin: cmake --preset fuzz && cmake --build --preset fuzz" >&2; exit 2; }
  corpus=build/fuzz/corpus/$t findings=build/fuzz/findings/$t
  mkdir -p "$corpus" "$findings"
  log=build/fuzz/fuzz_$t.log
  # ASan: leaks are findings too; UBSan stops at the first report (compiled in). A
  # malloc too large to satisfy returns null as in a plain build (HDF5 checks it and
  # fails the open); tests/fuzz/lsan.supp says which leak inside HDF5 is not ours, and
  # needs the slow unwinder (libhdf5 has no frame pointers; it costs about a third).
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:fast_unwind_on_malloc=0 \
  LSAN_OPTIONS=suppressions=tests/fuzz/lsan.supp "$bin" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$findings/" \
    "$corpus" tests/fuzz/corpus/"$t" > "$log" 2>&1 || true
  # fork mode prints "#N: cov: ... time: Ts ..." lines, N counting every job's executions
  last=$(grep -E '^#[0-9]+: cov' "$log" | tail -1 || true)
  execs=$(sed -nE 's/^#([0-9]+):.*/\1/p' <<<"$last")
  fuzzed=$(sed -nE 's/.* time: ([0-9]+)s.*/\1/p' <<<"$last")
  faults=$(find "$findings" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  echo "fuzz $t: ${fuzzed:-0} s fuzzed (of ${seconds} asked), ${execs:-0} executions; faults in $findings: $faults (log $log)"
done
