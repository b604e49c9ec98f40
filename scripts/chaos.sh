#!/usr/bin/env bash
# Chaos checks of `campaign run` (issue #16): kills at random moments (and inside a database
# commit and a checkpoint's write), a stopped worker, a full disk, two coordinators at once.
# scripts/chaos.py says what each checks; this runs them on the rough-terrain study's smoke
# preset (63 runs, 21 beds) with the release build, root for the tmpfs. Arguments go to chaos.py:
#   scripts/chaos.sh                      # all four checks, 20 kills, a seed from the clock
#   scripts/chaos.sh kills --seed 4242    # replay one seed's kills
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ! -x build/release/campaign/campaign || ! -e build/release/tests/chaos/libkill_at_write.so ]]; then
  echo "chaos.sh: build first: cmake --preset release && cmake --build --preset release" >&2
  exit 2
fi
export OMP_WAIT_POLICY=PASSIVE
exec python3 scripts/chaos.py --study studies/rough_terrain.yaml --preset smoke --kills 20 "$@"
