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
    args = ap.parse_args()

    bench = os.path.join(args.build, "engine", "bench")
    crosscheck = os.path.abspath(os.path.join(bench, "dem_crosscheck"))
    dem_bench = os.path.abspath(os.path.join(bench, "dem_bench"))
    for exe in (crosscheck, dem_bench):
        if not os.path.exists(exe):
            sys.exit(f"liggghts_bench: {exe} missing; build the targets dem_bench dem_crosscheck")
    os.makedirs(args.workdir, exist_ok=True)
    N, S = args.particles, args.steps
    settle_steps = int(args.settle_time / DT)  # as dem_bench: static_cast<long>(t / dt)

    # the same initial state as dem_bench (lattice_pour, side 0.1 m, seed 1)
    scene = os.path.join(args.workdir, "scene.txt")
    subprocess.run(["nice", crosscheck, "--scene", "pour", "--particles", str(N), "--side", "0.1",
                    "--seed", "1", "--settle-time", repr(args.settle_time), "--describe",
                    scene], check=True)
    desc = xc.parse_description(scene)
    inp = xc.write_liggghts_input(desc, args.workdir, runs=[settle_steps, S],  # our skin
                                  dump=False, processors="* * 1")
    cmd = ["nice", args.mpirun, "--allow-run-as-root", "-np", str(args.procs), args.liggghts,
           "-in", os.path.basename(inp), "-echo", "none", "-log", "log.liggghts"]
    print(f"LIGGGHTS: {N} spheres, settle {settle_steps} steps (untimed), then {S} timed steps, "
          f"{args.procs} MPI ranks", flush=True)
    t0 = time.time()
    with open(os.path.join(args.workdir, "screen.txt"), "w") as f:
        rc = subprocess.run(cmd, cwd=args.workdir, stdout=f, stderr=subprocess.STDOUT).returncode
    log = open(os.path.join(args.workdir, "log.liggghts")).read()
    if rc != 0 or "ERROR" in log or "Lost atoms" in log:
        sys.exit(f"liggghts_bench: LIGGGHTS failed (rc {rc}), see {args.workdir}/log.liggghts")
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                       log)
    if len(loops) < 2 or int(loops[-1][2]) != S:
        sys.exit("liggghts_bench: no 'Loop time' line for the timed run in log.liggghts")
    loop_time, atoms = float(loops[-1][0]), int(loops[-1][3])
    lig_rate = atoms * S / loop_time
    print(f"LIGGGHTS: timed run {S} steps in {loop_time:.3f} s with {atoms} atoms "
          f"(settle {float(loops[-2][0]):.1f} s; total wall {time.time() - t0:.0f} s)")

    print(f"ours: dem_bench --particles {N} --steps {S} --threads {args.procs} "
          f"--settle-time {args.settle_time}", flush=True)
    r = subprocess.run(["nice", dem_bench, "--particles", str(N), "--steps", str(S), "--threads",
                        str(args.procs), "--settle-time", repr(args.settle_time)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"liggghts_bench: dem_bench failed:\n{r.stdout}{r.stderr}")
    for line in r.stdout.splitlines():
        print("  " + line)
    m = re.search(r"particle-steps/s: ([0-9.eE+-]+)", r.stdout)
    if not m:
        sys.exit("liggghts_bench: no 'particle-steps/s' in dem_bench's output")
    our_rate = float(m.group(1))
    print(f"LIGGGHTS particle-steps/s: {lig_rate:.4g}")
    print(f"ours particle-steps/s: {our_rate:.4g}")
    print(f"ratio ours/LIGGGHTS: {our_rate / lig_rate:.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
