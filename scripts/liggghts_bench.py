#!/usr/bin/env python3
"""Throughput of LIGGGHTS 3.8 and of our engine on dem_bench's scene.

The scene is dem_bench's (engine/bench/dem_bench.cpp, terra::lattice_pour): a periodic
0.1 m x 0.1 m box of N paper-material spheres, diameters uniform in 4-8 mm, plane floor
at z = 0, gravity, poured from a jittered lattice (seed 1) and settled for --settle-time
seconds (untimed), then S timed steps. dem_crosscheck --describe writes the identical
initial state for LIGGGHTS; LIGGGHTS runs with 2 MPI ranks
(`mpirun --allow-run-as-root -np 2 liggghts`, processor grid split in x and y only),
`pair gran model hertz/stiffness tangential history cohesion sjkr rolling_friction cdt`,
the same neighbour skin as ours (the engine's default), `run <settle>` then the
timed `run S`; its rate is N*S / the "Loop time of" of that last run. Then dem_bench runs
with the same N, S, settle time and --threads 2. The last line is the ratio ours/LIGGGHTS.

  scripts/liggghts_bench.py --build build/release                  # N=5000, S=1000, 0.5 s
  scripts/liggghts_bench.py --build build/release --particles 37000 --steps 2000 \\
      --settle-time 1.0                                             # the paper-size case
  scripts/liggghts_bench.py --build build/release --particles 37000 --steps 1000 \\
      --settle-time 2.5 --settled --pairs 4 --workdir /tmp/lb37k    # a settled bed

With --settled dem_bench settles the bed once, untimed, into its --bed-cache, and both
engines start every timed run from those positions at rest (dem_crosscheck --bed writes
them for LIGGGHTS), with no tangential history: the same state, so the timed steps see
only the few rebuilds of a bed settling back; the pairs alternate, LIGGGHTS first.

The default case takes about half a minute on two quiet cores. The 37,000-particle case
takes about 15-20 minutes there (mostly the untimed 1 s settle, ~8 min in each engine),
and much longer when the cores are shared: the figures are only meaningful on an
otherwise idle machine (OpenMP and MPI both suffer badly from oversubscription).
LIGGGHTS prints that this model combination is not in its whitelist and runs an
unoptimised kernel ("up to 20 %" slower); that is how the Debian build runs the paper's
model. Python standard library only.
"""
import argparse
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import liggghts_crosscheck as xc  # noqa: E402

DT = 3e-5  # dem_bench's default time step


def liggghts_rate(args, workdir, inp, steps):
    """Runs a LIGGGHTS input; returns the rate of its last run (atoms * steps / loop time)."""
    cmd = ["nice", args.mpirun, "--allow-run-as-root", "-np", str(args.procs), args.liggghts,
           "-in", os.path.basename(inp), "-echo", "none", "-log", "log.liggghts"]
    with open(os.path.join(workdir, "screen.txt"), "w") as f:
        rc = subprocess.run(cmd, cwd=workdir, stdout=f, stderr=subprocess.STDOUT).returncode
    log = open(os.path.join(workdir, "log.liggghts")).read()
    if rc != 0 or "ERROR" in log or "Lost atoms" in log:
        sys.exit(f"liggghts_bench: LIGGGHTS failed (rc {rc}), see {workdir}/log.liggghts")
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                       log)
    if not loops or int(loops[-1][2]) != steps:
        sys.exit(f"liggghts_bench: no 'Loop time' line for the timed run in {workdir}/log.liggghts")
    loop_time, atoms = float(loops[-1][0]), int(loops[-1][3])
    return atoms * steps / loop_time, loop_time, atoms


def our_rate(args, extra):
    """Runs dem_bench; returns its particle-steps/s and its output."""
    dem_bench = os.path.abspath(os.path.join(args.build, "engine", "bench", "dem_bench"))
    cmd = ["nice", dem_bench, "--particles", str(args.particles), "--steps", str(args.steps),
           "--threads", str(args.procs), "--settle-time", repr(args.settle_time)] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"liggghts_bench: dem_bench failed:\n{r.stdout}{r.stderr}")
    m = re.search(r"particle-steps/s: ([0-9.eE+-]+)", r.stdout)
    if not m:
        sys.exit("liggghts_bench: no 'particle-steps/s' in dem_bench's output")
    return float(m.group(1)), r.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build/release", help="CMake build directory")
    ap.add_argument("--particles", type=int, default=5000)
    ap.add_argument("--steps", type=int, default=1000, help="timed steps")
    ap.add_argument("--settle-time", type=float, default=0.5, help="untimed settle, s")
    ap.add_argument("--procs", type=int, default=2, help="LIGGGHTS MPI ranks / our threads")
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("--mpirun", default="mpirun")
    ap.add_argument("--workdir", default="/tmp/liggghts_bench")
    ap.add_argument("--settled", action="store_true",
                    help="time both engines on one settled bed: dem_bench settles it once and keeps "
                         "it in --workdir (--bed-cache); both start every timed run from it at rest, "
                         "--pairs runs of each, alternating")
    ap.add_argument("--pairs", type=int, default=1, help="alternating timed runs (with --settled)")
    ap.add_argument("--dem-bench-arg", action="append", default=[],
                    help="an extra argument for dem_bench (repeatable), e.g. --dem-bench-arg=--kernel=scalar")
    args = ap.parse_args()

    crosscheck = os.path.abspath(os.path.join(args.build, "engine", "bench", "dem_crosscheck"))
    if not os.path.exists(crosscheck):
        sys.exit(f"liggghts_bench: {crosscheck} missing; build the targets dem_bench dem_crosscheck")
    os.makedirs(args.workdir, exist_ok=True)
    N, S = args.particles, args.steps
    settle_steps = int(args.settle_time / DT)  # as dem_bench: static_cast<long>(t / dt)

    # the same initial state as dem_bench (lattice_pour, side 0.1 m, seed 1), or the bed it settled
    extra = list(args.dem_bench_arg)
    bed = []
    if args.settled:
        cache = os.path.join(args.workdir, f"ours_{N}_{args.settle_time}.h5")
        extra += ["--bed-cache", cache]
        our_rate(args, extra)  # settles and caches the bed the first time
        bed = ["--bed", cache]
    scene = os.path.join(args.workdir, "scene.txt")
    subprocess.run(["nice", crosscheck, "--scene", "pour", "--particles", str(N), "--side", "0.1",
                    "--seed", "1", "--settle-time", repr(args.settle_time), "--describe",
                    scene] + bed, check=True)
    desc = xc.parse_description(scene)
    runs = [S] if args.settled else [settle_steps, S]
    inp = xc.write_liggghts_input(desc, args.workdir, runs=runs, dump=False, processors="* * 1")  # our skin
    if not args.settled:
        print(f"LIGGGHTS: {N} spheres, settle {settle_steps} steps (untimed), then {S} timed steps, "
              f"{args.procs} MPI ranks", flush=True)
        lig, loop_time, atoms = liggghts_rate(args, args.workdir, inp, S)
        print(f"LIGGGHTS: timed run {S} steps in {loop_time:.3f} s with {atoms} atoms")
        pairs = [(lig, our_rate(args, extra))]
    else:
        pairs = []
        for k in range(args.pairs):
            lig, loop_time, atoms = liggghts_rate(args, args.workdir, inp, S)
            ours = our_rate(args, extra)
            print(f"pair {k + 1}: LIGGGHTS {lig:.4g} ({atoms} atoms, {S} steps in {loop_time:.3f} s), "
                  f"ours {ours[0]:.4g}, ratio {ours[0] / lig:.3g}", flush=True)
            pairs.append((lig, ours))
    for line in pairs[-1][1][1].splitlines():
        print("  " + line)
    ratios = sorted(o[0] / l for l, o in pairs)
    print(f"LIGGGHTS particle-steps/s: {pairs[-1][0]:.4g}")
    print(f"ours particle-steps/s: {pairs[-1][1][0]:.4g}")
    print(f"ratio ours/LIGGGHTS: {ratios[0]:.3g}" if len(ratios) == 1 else
          f"ratio ours/LIGGGHTS: {ratios[0]:.3g} to {ratios[-1]:.3g} over {len(ratios)} pairs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
