#!/usr/bin/env bash
# Installs, from Debian 12's archive, exactly the packages this project needs
# that are not installed yet. Idempotent and non-interactive; run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsqlite3-dev sqlite3 libyaml-cpp-dev libhdf5-dev
  catch2 libcli11-dev libfmt-dev python3
  # Google Highway: SIMD with runtime dispatch (the contact evaluator uses AVX-512 where
  # the CPU has it and SSE4 where not, from one portable binary)
  libhwy-dev
  # campaign plot: gnuplot-nox has the pngcairo and svg terminals without X or Qt
  # (gnuplot-qt and gnuplot-x11 pull in a GUI stack); DejaVu is the figures' font
  gnuplot-nox fonts-dejavu-core
)
# Optional extras: LIGGGHTS for the cross-check against the paper's engine.
if [[ "${WHEELSOIL_WITH_LIGGGHTS:-0}" == "1" ]]; then
  packages+=(liggghts)
fi
# The browser tests of `campaign report` (ctest --preset browser, label browser): Debian's
# Chromium, run headless in a network namespace of its own (unshare, from util-linux).
# Only where those tests run: .ci/run asks for it with WHEELSOIL_WITH_BROWSER=1.
if [[ "${WHEELSOIL_WITH_BROWSER:-0}" == "1" ]]; then
  packages+=(chromium util-linux)
fi
# The tests of label slurm (ctest --preset slurm) and the worked example of "Running on a
# cluster": a real one-node scheduler, which scripts/local-slurm.sh configures and starts.
# Only where those run: .ci/run and scripts/local-slurm.sh ask for it with WHEELSOIL_WITH_SLURM=1.
if [[ "${WHEELSOIL_WITH_SLURM:-0}" == "1" ]]; then
  packages+=(slurm-wlm munge)
fi
# Optional extras: ParaView for scripts/render_snapshot.py (large); Debian's ParaView
# renders through X only, so xvfb gives it a display on a headless machine.
if [[ "${WHEELSOIL_WITH_PARAVIEW:-0}" == "1" ]]; then
  packages+=(paraview python3-paraview xvfb xauth)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if (( ${#missing[@]} == 0 )); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (or: sudo $0)" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
