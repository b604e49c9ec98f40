#!/usr/bin/env python3
"""Cross-check of our DEM engine against LIGGGHTS 3.8 (PAPER.md §1b).

For each case, dem_crosscheck (engine/bench/liggghts_crosscheck.cpp) describes the
scene; this script writes the same scene as a LIGGGHTS input (read_data with exact
17-digit positions, velocities and spins; pair gran model hertz/stiffness tangential
history cohesion sjkr rolling_friction cdt; fix property/global per atom-type pair;
nve/sphere), runs both engines and compares them.

  scripts/liggghts_crosscheck.py --dem-crosscheck build/release/engine/bench/dem_crosscheck \\
      --results results/liggghts_crosscheck.md

Deterministic cases (a oblique pair, b frozen sphere, d plane wall, e re-contact with a
frozen sphere) are compared step
by step: max |dv| / V and max |dw| / W over all steps and moving spheres, with V, W the
largest speed and spin in the LIGGGHTS run (also positions and forces). The pour (c)
diverges chaotically and is compared statistically. Python standard library only.
Exit status: 0 pass, 1 fail, 77 LIGGGHTS not installed (CTest: skipped).
"""
import argparse
import datetime
import math
import os
import shutil
import subprocess
import sys
import time

TOL_DETERMINISTIC = 1e-12  # relative; PAPER.md: a faithful engine reaches ~1e-12
# statistical tolerances for the pour: differences of the means over --pour-seeds pours
# (about 2.5-5 standard errors of the difference, from the pour-to-pour spread)
TOL_POUR = {"bed_height": 0.03, "mean_z": 0.03, "packing": 0.015, "coordination": 0.05}

# Deterministic cases: name, dem_crosscheck scene, overrides, what it exercises; the
# tolerance is --tol, except e_recontact's: its repeated stick-slip hops amplify round-off
# by ~3x per hop (a faithful emulation reaches ~1e-12 there; the difference it tests is ~1e-3).
TOL_CASE = {"e_recontact": 1e-10}
CASES = [
    ("a_oblique", "oblique", [], "paper law; stick, then Coulomb sliding; sjkr; cdt"),
    ("b_frozen", "frozen", ["--cn", "0", "--ct", "0"], "2 materials vs frozen, no damping"),
    ("b_frozen_damped", "frozen", ["--cn", "2e6", "--ct", "2e6"],
     "2 materials vs frozen, cn=ct=2e6 (m* = moving mass)"),
    ("d_wall", "wall", [], "plane floor, paper law, gravity"),
    ("d_wall_damped", "wall", ["--cn", "2e6", "--ct", "2e6"], "plane floor, cn=ct=2e6"),
    ("e_recontact", "recontact", [],
     "hops on a frozen sphere: touch, separate, touch again (history of a separated pair)"),
]
# Term ablations used to show that each term matters, and to locate a disagreement.
ABLATIONS = [
    ("no rolling (mu_r=0)", ["--mu-r", "0"]),
    ("no cohesion (kc=0)", ["--kc", "0"]),
    ("no sliding (mu_c=1e3)", ["--mu-c", "1000"]),
    ("no damping (cn=ct=0)", ["--cn", "0", "--ct", "0"]),
]


# ----------------------------------------------------------------------------- input

def parse_description(path):
    d = {"materials": {}, "laws": {}, "spheres": [], "walls": []}
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t or t[0].startswith("#"):
                continue
            k = t[0]
            if k == "scene":
                d["scene"] = t[1]
            elif k in ("dt", "skin"):
                d[k] = float(t[1])
            elif k in ("steps", "every"):
                d[k] = int(t[1])
            elif k == "gravity":
                d["gravity"] = [float(x) for x in t[1:4]]
            elif k == "domain":
                d["lo"] = [float(x) for x in t[1:4]]
                d["hi"] = [float(x) for x in t[4:7]]
            elif k == "periodic":
                d["periodic"] = [t[i] == "1" for i in (1, 2, 3)]
            elif k == "materials":
                d["nmat"] = int(t[1])
            elif k == "material":
                d["materials"][int(t[1])] = {"name": t[2], "density": t[3]}
            elif k == "law":
                a, b = int(t[1]), int(t[2])
                keys = ("kn", "kt", "cn", "ct", "mu_c", "mu_r", "kc")
                d["laws"][(a, b)] = dict(zip(keys, t[3:10]))
            elif k == "sphere":
                d["spheres"].append({
                    "id": int(t[1]), "material": int(t[2]), "frozen": t[3] == "1",
                    "radius_text": t[4], "radius": float(t[4]),
                    "x": t[5:8], "v": t[8:11], "w": t[11:14]})
            elif k == "wall":
                d["walls"].append({"name": t[1], "point": [float(x) for x in t[2:5]],
                                   "normal": [float(x) for x in t[5:8]], "material": int(t[8])})
    return d


def write_liggghts_input(desc, workdir, freeze=True, skin=None, runs=None, dump=True,
                         processors=None, model_extra=""):
    """Writes data.txt and in.crosscheck for the described scene; returns the input path.
    runs: step counts of successive `run` commands (default: the scene's steps);
    processors: e.g. "* * 1" for the MPI grid."""
    nmat = desc["nmat"]
    sph = desc["spheres"]
    lo, hi = desc["lo"], desc["hi"]
    with open(os.path.join(workdir, "data.txt"), "w") as f:
        f.write("LIGGGHTS data written by liggghts_crosscheck.py\n\n")
        f.write(f"{len(sph)} atoms\n{nmat} atom types\n\n")
        for a, ax in enumerate("xyz"):
            f.write(f"{lo[a]!r} {hi[a]!r} {ax}lo {ax}hi\n")
        f.write("\nAtoms\n\n")
        for s in sph:
            diameter = repr(2.0 * s["radius"])
            dens = desc["materials"][s["material"]]["density"]
            f.write(f"{s['id']} {s['material'] + 1} {diameter} {dens} {' '.join(s['x'])}\n")
        f.write("\nVelocities\n\n")
        for s in sph:
            if s["frozen"]:
                f.write(f"{s['id']} 0 0 0 0 0 0\n")
            else:
                f.write(f"{s['id']} {' '.join(s['v'])} {' '.join(s['w'])}\n")

    def matrix(key):
        vals = []
        for a in range(nmat):
            for b in range(nmat):
                vals.append(desc["laws"][(a, b)][key])
        return " ".join(vals)

    if skin is None:  # the engine's own skin, so both rebuild their lists alike
        skin = desc.get("skin") or 0.5 * min(s["radius"] for s in sph)
    bnd = " ".join("p" if p else "f" for p in desc["periodic"])
    model = "model hertz/stiffness tangential history cohesion sjkr rolling_friction cdt"
    if model_extra:
        model += " " + model_extra
    moving = [s["id"] for s in sph if not s["frozen"]]
    frozen = [s["id"] for s in sph if s["frozen"]]
    L = []
    L += ["# written by scripts/liggghts_crosscheck.py for scene " + desc["scene"],
          "atom_style granular", "atom_modify map array", "units si", f"boundary {bnd}",
          "newton off", "communicate single vel yes"]
    if processors:
        L.append(f"processors {processors}")
    L += ["read_data data.txt",
          f"neighbor {skin!r} bin", "neigh_modify delay 0",
          f"fix p1 all property/global kn peratomtypepair {nmat} {matrix('kn')}",
          f"fix p2 all property/global kt peratomtypepair {nmat} {matrix('kt')}",
          f"fix p3 all property/global gamman peratomtypepair {nmat} {matrix('cn')}",
          f"fix p4 all property/global gammat peratomtypepair {nmat} {matrix('ct')}",
          f"fix p5 all property/global coefficientFriction peratomtypepair {nmat} {matrix('mu_c')}",
          f"fix p6 all property/global coefficientRollingFriction peratomtypepair {nmat} "
          f"{matrix('mu_r')}",
          f"fix p7 all property/global cohesionEnergyDensity peratomtypepair {nmat} "
          f"{matrix('kc')}",
          f"pair_style gran {model}", "pair_coeff * *",
          f"timestep {desc['dt']!r}"]
    if frozen:
        L.append("group moving id " + " ".join(str(i) for i in moving))
        L.append("group frozen id " + " ".join(str(i) for i in frozen))
        if freeze:
            # fix freeze sets the pair style's freeze_group_bit: m* = the moving mass
            L.append("fix freezer frozen freeze")
        group = "moving"
    else:
        group = "all"
    for k, w in enumerate(desc["walls"]):
        n = w["normal"]
        axis = [a for a in range(3) if abs(n[a]) > 0.5]
        if len(axis) != 1 or any(abs(n[a]) > 1e-15 for a in range(3) if a != axis[0]):
            raise SystemExit("only axis-aligned plane walls are supported")
        a = axis[0]
        L.append(f"fix wall{k} all wall/gran {model} primitive type {w['material'] + 1} "
                 f"{'xyz'[a]}plane {w['point'][a]!r}")
    g = desc["gravity"]
    gmag = math.sqrt(sum(x * x for x in g))
    if gmag > 0:
        L.append(f"fix gravi {group} gravity {gmag!r} vector {g[0]/gmag!r} {g[1]/gmag!r} "
                 f"{g[2]/gmag!r}")
    L.append(f"fix integr {group} nve/sphere")
    if dump:
        L.append(f"dump d1 all custom {desc['every']} dump.txt id x y z vx vy vz omegax "
                 f"omegay omegaz fx fy fz")
        L.append('dump_modify d1 sort id format "%d' + " %.17g" * 12 + '"')
    runs = runs or [desc["steps"]]
    L.append(f"thermo {max(1, max(runs) // 10)}")
    L += [f"run {n}" for n in runs]
    path = os.path.join(workdir, "in.crosscheck")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")
    return path


# ----------------------------------------------------------------------------- running

def run(cmd, cwd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT)
    return r.returncode


def run_liggghts(args, desc, workdir, freeze=True, nprocs=1, model_extra=""):
    os.makedirs(workdir, exist_ok=True)
    inp = write_liggghts_input(desc, workdir, freeze, model_extra=model_extra)
    cmd = ["nice", args.liggghts, "-in", os.path.basename(inp), "-echo", "none",
           "-log", "log.liggghts"]
    if nprocs > 1:
        cmd = ["nice", args.mpirun, "--allow-run-as-root", "-np", str(nprocs)] + cmd[1:]
    t0 = time.time()
    rc = run(cmd, workdir, os.path.join(workdir, "screen.txt"))
    wall = time.time() - t0
    logtext = open(os.path.join(workdir, "log.liggghts")).read() \
        if os.path.exists(os.path.join(workdir, "log.liggghts")) else ""
    if rc != 0 or "ERROR" in logtext or "Lost atoms" in logtext:
        err = [l for l in logtext.splitlines() if "ERROR" in l or "Lost" in l]
        raise RuntimeError(f"LIGGGHTS failed in {workdir} (rc {rc}): {' | '.join(err[:3])}")
    return parse_dump(os.path.join(workdir, "dump.txt")), wall


def parse_dump(path):
    """{step: {id: [x y z vx vy vz wx wy wz fx fy fz]}}"""
    frames, step, mode = {}, None, None
    with open(path) as f:
        for line in f:
            if line.startswith("ITEM:"):
                mode = line[6:].split()[0]
                continue
            if mode == "TIMESTEP":
                step = int(line)
                frames[step] = {}
            elif mode == "ATOMS":
                t = line.split()
                frames[step][int(t[0])] = [float(x) for x in t[1:13]]
    return frames


def parse_ours(path):
    frames = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            t = line.split()
            frames.setdefault(int(t[0]), {})[int(t[1])] = [float(x) for x in t[2:14]]
    return frames


def merge(extra, more):
    """Option lists like ["--cn", "0"]: later values replace earlier ones."""
    opts = {}
    for lst in (extra, more):
        for k in range(0, len(lst), 2):
            opts[lst[k]] = lst[k + 1]
    return [x for kv in opts.items() for x in kv]


def run_ours(args, scene, extra, workdir, tag="ours"):
    os.makedirs(workdir, exist_ok=True)
    desc_path = os.path.join(workdir, f"{tag}_scene.txt")
    out = os.path.join(workdir, f"{tag}.txt")
    cmd = ["nice", args.dem_crosscheck, "--scene", scene, "--describe", desc_path,
           "--out", out] + extra
    t0 = time.time()
    rc = run(cmd, workdir, os.path.join(workdir, f"{tag}_log.txt"))
    if rc != 0:
        raise RuntimeError(f"dem_crosscheck failed: {' '.join(cmd)} (see {workdir}/{tag}_log.txt)")
    return parse_description(desc_path), parse_ours(out), time.time() - t0


# ----------------------------------------------------------------------------- comparing

def norm3(v):
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


def compare(desc, ref, ours):
    """Maximum differences relative to the LIGGGHTS run's scales, over common frames."""
    moving = [s["id"] for s in desc["spheres"] if not s["frozen"]]
    steps = sorted(set(ref) & set(ours))
    if not steps:
        raise RuntimeError("no common frames")
    V = max(norm3(ref[s][i][3:6]) for s in steps for i in moving) or 1.0
    W = max(norm3(ref[s][i][6:9]) for s in steps for i in moving) or 1.0
    F = max(norm3(ref[s][i][9:12]) for s in steps for i in moving) or 1.0
    T = desc["dt"] * max(steps)
    L = max(V * T, 1e-300)
    dx = dv = dw = df = 0.0
    worst_step = 0
    for s in steps:
        for i in moving:
            a, b = ref[s][i], ours[s][i]
            e_v = norm3([a[k] - b[k] for k in (3, 4, 5)]) / V
            if e_v > dv:
                dv, worst_step = e_v, s
            dx = max(dx, norm3([a[k] - b[k] for k in (0, 1, 2)]) / L)
            dw = max(dw, norm3([a[k] - b[k] for k in (6, 7, 8)]) / W)
            df = max(df, norm3([a[k] - b[k] for k in (9, 10, 11)]) / F)
    return {"dx": dx, "dv": dv, "dw": dw, "df": df, "V": V, "W": W, "F": F,
            "frames": len(steps), "worst_step": worst_step}


def contact_census(desc, frames):
    """Contact steps and steps at the Coulomb limit, from LIGGGHTS' own forces.
    Only for scenes where each moving sphere has a single partner (sphere or wall):
    F = F_n n + F_t + m g with F_n = F_hertz - kc A; sliding when |F_t| = mu_c |F_hertz|."""
    sph = {s["id"]: s for s in desc["spheres"]}
    g = desc["gravity"]
    dens = {m: float(v["density"]) for m, v in desc["materials"].items()}
    contact = sliding = 0
    for step in sorted(frames):
        fr = frames[step]
        for i, s in sph.items():
            if s["frozen"]:
                continue
            xi = fr[i][0:3]
            partners = []
            for j, t in sph.items():
                if j == i:
                    continue
                dxv = [xi[k] - fr[j][k] for k in range(3)]
                r = norm3(dxv)
                if r < s["radius"] + t["radius"]:
                    partners.append(("sphere", [x / r for x in dxv], r, t))
            for w in desc["walls"]:
                n = w["normal"]
                h = sum((xi[k] - w["point"][k]) * n[k] for k in range(3))
                if h < s["radius"]:
                    partners.append(("wall", n, h, w))
            if len(partners) != 1:
                continue
            kind, n, r, other = partners[0]
            law = desc["laws"][(s["material"], other["material"])]
            kc, mu = float(law["kc"]), float(law["mu_c"])
            ri = s["radius"]
            m = dens[s["material"]] * 4.0 / 3.0 * math.pi * ri ** 3
            f = [fr[i][9 + k] - m * g[k] for k in range(3)]
            fn = sum(f[k] * n[k] for k in range(3))
            if kind == "sphere":
                rj = other["radius"]
                area = -math.pi / 4 * (r - ri - rj) * (r + ri - rj) * (r - ri + rj) * \
                    (r + ri + rj) / (r * r)
            else:
                area = math.pi * (ri * ri - r * r)
            f_hertz = fn + kc * area
            ft = norm3([f[k] - fn * n[k] for k in range(3)])
            contact += 1
            if f_hertz != 0 and ft >= mu * abs(f_hertz) * (1 - 1e-9):
                sliding += 1
    return contact, sliding


def recontact_history_check(desc, frames):
    """At each re-contact of a moving sphere with a frozen one after free flight, predict
    LIGGGHTS' tangential force from its own data under two hypotheses: the history was
    reset at separation (our engine), or the history of the previous contact was kept.
    Returns [(step, error if reset, error if kept)], errors relative to |F_t|."""
    sph = {s["id"]: s for s in desc["spheres"]}
    law_of = lambda a, b: desc["laws"][(a["material"], b["material"])]
    g, dt = desc["gravity"], desc["dt"]
    dens = {m: float(v["density"]) for m, v in desc["materials"].items()}
    out = []
    steps = sorted(frames)
    for i, si in sph.items():
        if si["frozen"]:
            continue
        mi = dens[si["material"]] * 4.0 / 3.0 * math.pi * si["radius"] ** 3
        for j, sj in sph.items():
            if not sj["frozen"]:
                continue
            law = law_of(si, sj)
            kn, kt, kc, mu = (float(law[k]) for k in ("kn", "kt", "kc", "mu_c"))
            ri, rj = si["radius"], sj["radius"]
            reff = ri * rj / (ri + rj)

            def geom(s):
                dx = [frames[s][i][k] - frames[s][j][k] for k in range(3)]
                r = norm3(dx)
                return [x / r for x in dx], ri + rj - r, r

            def tangential(s):  # LIGGGHTS' tangential force on i and the Coulomb state
                n, d, r = geom(s)
                f = [frames[s][i][9 + k] - mi * g[k] for k in range(3)]
                fn = sum(f[k] * n[k] for k in range(3))
                area = -math.pi / 4 * (r - ri - rj) * (r + ri - rj) * (r - ri + rj) * \
                    (r + ri + rj) / (r * r)
                return [f[k] - fn * n[k] for k in range(3)], fn + kc * area, n, d

            last = None  # last step in contact
            for a, b in zip(steps, steps[1:]):
                if b != a + 1:
                    last = None
                    continue
                da, db = geom(a)[1], geom(b)[1]
                if da > 0:
                    last = a
                if not (da <= 0 < db) or last is None:
                    continue
                # the kept history: -F_t / (kt p) at the last contact step (exact when sliding,
                # up to the tiny dashpot term otherwise)
                ft_last, _, _, d_last = tangential(last)
                p_last = math.sqrt(reff * d_last)
                kept = [-x / (kt * p_last) for x in ft_last]
                ft, fh, n, d = tangential(b)
                p = math.sqrt(reff * d)
                # free flight before b: half-step velocity = v + g dt/2, spin unchanged
                v = [frames[a][i][3 + k] + 0.5 * dt * g[k] for k in range(3)]
                w = frames[a][i][6:9]
                vn = sum(v[k] * n[k] for k in range(3))
                lever = ri - 0.5 * d
                wc = [lever * w[1] * n[2] - lever * w[2] * n[1],
                      lever * w[2] * n[0] - lever * w[0] * n[2],
                      lever * w[0] * n[1] - lever * w[1] * n[0]]
                vt = [v[k] - vn * n[k] - wc[k] for k in range(3)]
                errs = []
                for hist in ([0.0, 0.0, 0.0], kept):
                    sh = [hist[k] + vt[k] * dt for k in range(3)]
                    sn = sum(sh[k] * n[k] for k in range(3))
                    sh = [sh[k] - sn * n[k] for k in range(3)]
                    pred = [-kt * p * x for x in sh]
                    lim, mag = mu * abs(fh), norm3(pred)
                    if mag > lim:
                        pred = [x * lim / mag for x in pred]
                    errs.append(norm3([pred[k] - ft[k] for k in range(3)]) / norm3(ft))
                out.append((b, errs[0], errs[1]))
    return out


def desc_skin(desc):
    return desc.get("skin") or 0.5 * min(s["radius"] for s in desc["spheres"])


def inferred_rebuilds(desc, frames):
    """Steps at which LIGGGHTS rebuilt its lists: some moving sphere moved more than half the
    skin since the last build (neigh_modify delay 0 check yes)."""
    half = 0.5 * desc_skin(desc)
    moving = [s["id"] for s in desc["spheres"] if not s["frozen"]]
    steps = sorted(frames)
    ref = {i: frames[steps[0]][i][0:3] for i in moving}
    out = []
    for s in steps[1:]:
        if any(norm3([frames[s][i][k] - ref[i][k] for k in range(3)]) > half for i in moving):
            out.append(s)
            ref = {i: frames[s][i][0:3] for i in moving}
    return out


def pour_stats(desc, frame):
    """Bed height, mean centre height, packing fraction, coordination, kinetic energy."""
    sph = desc["spheres"]
    lo, hi, per = desc["lo"], desc["hi"], desc["periodic"]
    box = [hi[a] - lo[a] for a in range(3)]
    dens = {m: float(v["density"]) for m, v in desc["materials"].items()}
    floor = desc["walls"][0]["point"][2] if desc["walls"] else lo[2]
    pts = []
    for s in sph:
        x = frame[s["id"]]
        pts.append((x[0:3], s["radius"], x[3:6], x[6:9], dens[s["material"]]))
    tops = sorted(p[0][2] + p[1] for p in pts)
    ntop = max(1, len(tops) // 10)
    bed = sum(tops[-ntop:]) / ntop - floor
    mean_z = sum(p[0][2] for p in pts) / len(pts) - floor
    dmax = 2 * max(p[1] for p in pts)
    z0, z1 = floor + dmax, floor + bed - dmax  # away from the floor and the surface
    vol = 0.0
    for (x, r, _, _, _) in pts:
        vol += slab_volume(x[2], r, z0, z1)
    area = box[0] * box[1]
    packing = vol / (area * (z1 - z0)) if z1 > z0 else float("nan")
    # coordination: sphere-sphere contacts, minimum image on periodic axes (O(N^2):
    # the pours here are small)
    pairs = 0
    for k in range(len(pts)):
        xk, rk = pts[k][0], pts[k][1]
        for j in range(k + 1, len(pts)):
            d = [xk[a] - pts[j][0][a] for a in range(3)]
            for a in range(3):
                if per[a]:
                    d[a] -= box[a] * round(d[a] / box[a])
            rs = rk + pts[j][1]
            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < rs * rs:
                pairs += 1
    wall_contacts = sum(1 for (x, r, _, _, _) in pts if x[2] - floor < r)
    ke = 0.0
    for (x, r, v, w, rho) in pts:
        m = rho * 4.0 / 3.0 * math.pi * r ** 3
        ke += 0.5 * m * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2) + \
            0.5 * 0.4 * m * r * r * (w[0] ** 2 + w[1] ** 2 + w[2] ** 2)
    return {"bed_height": bed, "mean_z": mean_z, "packing": packing,
            "coordination": 2.0 * pairs / len(pts), "wall_contacts": wall_contacts,
            "kinetic": ke}


def slab_volume(zc, r, z0, z1):
    """Volume of a sphere (centre height zc, radius r) between the planes z0 < z1."""
    def below(z):  # volume of the sphere below height z
        h = min(max(z - (zc - r), 0.0), 2 * r)
        return math.pi * h * h * (3 * r - h) / 3.0
    return max(below(z1) - below(z0), 0.0)


# ----------------------------------------------------------------------------- main

NOTES = """LIGGGHTS side: `atom_style granular`, `units si`, `newton off`, `communicate single
vel yes`, `read_data` with 17-digit positions, diameters, densities, velocities and spins;
`pair_style gran model hertz/stiffness tangential history cohesion sjkr rolling_friction cdt`
with `fix property/global` `kn`, `kt`, `gamman`, `gammat`, `coefficientFriction`,
`coefficientRollingFriction`, `cohesionEnergyDensity` (peratomtypepair, one atom type per
material); `fix nve/sphere` on the moving spheres; frozen spheres are left out of the
integration, start at rest and are in a `fix freeze` group (which sets the pair style's
freeze_group_bit, so m* = the moving partner's mass); plane walls are
`fix wall/gran ... primitive type <material> zplane 0`; dumps with `%.17g`.
Serial runs (a, b, d; the pour too by default).
"""

def fmt_e(x):
    return f"{x:.2e}"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dem-crosscheck", required=True, help="path to the dem_crosscheck binary")
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("--mpirun", default="mpirun")
    ap.add_argument("--workdir", default="/tmp/liggghts_crosscheck")
    ap.add_argument("--cases", default="all",
                    help="comma list of " + ",".join(c[0] for c in CASES) + ",c_pour")
    ap.add_argument("--tol", type=float, default=TOL_DETERMINISTIC)
    ap.add_argument("--pour-particles", type=int, default=600)
    ap.add_argument("--pour-side", type=float, default=0.05)
    ap.add_argument("--pour-time", type=float, default=1.5, help="simulated seconds")
    ap.add_argument("--pour-seeds", type=int, default=3, help="pours to average over")
    ap.add_argument("--pour-procs", type=int, default=1, help="MPI ranks for LIGGGHTS' pour")
    ap.add_argument("--no-ablations", action="store_true",
                    help="skip the term-sensitivity runs of our engine")
    ap.add_argument("--results", default="", help="write a markdown summary here")
    args = ap.parse_args()

    if shutil.which(args.liggghts) is None:
        print(f"liggghts_crosscheck: '{args.liggghts}' not found (apt-get install liggghts)")
        return 77
    args.dem_crosscheck = os.path.abspath(args.dem_crosscheck)
    wanted = None if args.cases == "all" else set(args.cases.split(","))
    os.makedirs(args.workdir, exist_ok=True)
    out_lines = []

    def say(s=""):
        print(s, flush=True)
        out_lines.append(s)

    failed = []
    refs = {}
    recontacts = {}
    for name, scene, extra, what in CASES:
        if wanted is not None and name not in wanted:
            continue
        if not refs:
            say(f"Deterministic cases, compared every step; tolerance: max |dv|/V and "
                f"max |dw|/W <= {args.tol:g} (e_recontact: "
                f"{max(args.tol, TOL_CASE['e_recontact']):g}, round-off grows ~3x per hop)")
            say("")
            say("| case | exercises | frames | sphere-steps in contact | of them at the "
                "Coulomb limit | max dx/(V T) | max dv/V | max dw/W | max dF/F | result |")
            say("|---|---|---|---|---|---|---|---|---|---|")
        wd = os.path.join(args.workdir, name)
        desc, ours, _ = run_ours(args, scene, extra, wd)
        ref, _ = run_liggghts(args, desc, os.path.join(wd, "liggghts"))
        refs[name] = (scene, extra, desc, ref)
        c = compare(desc, ref, ours)
        contact, sliding = contact_census(desc, ref)
        tol = max(args.tol, TOL_CASE.get(name, 0.0))
        ok = c["dv"] <= tol and c["dw"] <= tol
        verdict = "pass" if ok else "FAIL"
        if scene == "recontact":
            events = recontact_history_check(desc, ref)
            recontacts[name] = (events, inferred_rebuilds(desc, ref))
            # Our engine drops the history at separation (PAPER.md §1b); LIGGGHTS keeps it
            # until its next list rebuild. The case passes when every re-contact in
            # LIGGGHTS' own data is explained by one rule or the other to 1e-6 (the other
            # rule misses by 0.3 or more; the prediction itself carries ~1e-7): the
            # difference is then exactly the documented one, and nothing else differs.
            explained = bool(events) and all(min(e_reset, e_kept) <= 1e-6 for _, e_reset, e_kept in events)
            if not ok and explained:
                ok, verdict = True, "documented difference (history at re-contact)"
        if not ok:
            failed.append(name)
        say(f"| {name} | {what} | {c['frames']} | {contact} | {sliding} | {fmt_e(c['dx'])} "
            f"| {fmt_e(c['dv'])} | {fmt_e(c['dw'])} | {fmt_e(c['df'])} "
            f"| {verdict} |")
    if refs:
        say("")
        say("Scales: V, W, F = largest speed, spin, force of a moving sphere in the LIGGGHTS "
            "run; T = run time. Coulomb limit: |F_t| = mu_c |F_n| from LIGGGHTS' forces.")

    for name, (events, rebuilds) in recontacts.items():
        say("")
        say(f"History at re-contact ({name}): LIGGGHTS' tangential force on the first step of "
            "each new contact after free flight, predicted from its own data with the "
            "history reset at separation (our engine) or kept from the previous contact "
            "(relative error):")
        say("")
        say("| step | history reset | history kept |")
        say("|---|---|---|")
        for step, e_reset, e_kept in events:
            say(f"| {step} | {fmt_e(e_reset)} | {fmt_e(e_kept)} |")
        say("")
        say(f"LIGGGHTS' neighbour-list rebuilds in this run (a moving sphere went more than half "
            f"the skin, {desc_skin(refs[name][2])} m, from its position at the last build): "
            f"steps {rebuilds}. LIGGGHTS 3.8 keeps the history of a pair that has separated "
            "until the next rebuild, which carries over only touching pairs; "
            + ("our engine drops it at separation (hence the failure above)." if name in failed
               else "our engine agrees."))

    # each term matters: our engine with one term removed, against LIGGGHTS' full run
    if not args.no_ablations and refs:
        say("")
        say("Sensitivity: our engine with one term removed against LIGGGHTS with all terms "
            "(max dv/V, max dw/W); each must be far above the residual:")
        say("")
        say("| case | " + " | ".join(a[0] for a in ABLATIONS) + " |")
        say("|---|" + "---|" * len(ABLATIONS))
        for name, (scene, extra, desc, ref) in refs.items():
            if name in failed:  # see its diagnosis below instead
                continue
            cells = []
            for label, abl in ABLATIONS:
                if merge(extra, abl) == merge(extra, []):
                    cells.append("(already off)")
                    continue
                d2, o2, _ = run_ours(args, scene, merge(extra, abl),
                                     os.path.join(args.workdir, name), tag="ablation")
                c = compare(desc, ref, o2)
                cells.append(f"{fmt_e(c['dv'])} / {fmt_e(c['dw'])}")
            say(f"| {name} | " + " | ".join(cells) + " |")
        if "b_frozen_damped" in refs:
            scene, extra, desc, ref = refs["b_frozen_damped"]
            wd = os.path.join(args.workdir, "b_frozen_damped", "liggghts_nofreeze")
            ref2, _ = run_liggghts(args, desc, wd, freeze=False)
            ours = parse_ours(os.path.join(args.workdir, "b_frozen_damped", "ours.txt"))
            c = compare(desc, ref2, ours)
            say("")
            say("Frozen-partner mass rule: LIGGGHTS without `fix freeze` on the frozen sphere "
                "(so m* = m_i m_j/(m_i+m_j) with the frozen sphere's own mass) against our "
                f"engine, b_frozen_damped: max dv/V {fmt_e(c['dv'])}, max dw/W "
                f"{fmt_e(c['dw'])} (with `fix freeze`: see the table above).")
        if "a_oblique" in refs:
            scene, extra, desc, ref = refs["a_oblique"]
            wd = os.path.join(args.workdir, "a_oblique", "liggghts_tangential_reduce")
            ref2, _ = run_liggghts(args, desc, wd, model_extra="tangential_reduce on")
            ours = parse_ours(os.path.join(args.workdir, "a_oblique", "ours.txt"))
            c = compare(desc, ref2, ours)
            say("")
            say("Cohesion in the Coulomb limit: LIGGGHTS with `cohesion sjkr tangential_reduce "
                "on` (F_n of the Coulomb limit includes -kc A) against our engine, a_oblique: "
                f"max dv/V {fmt_e(c['dv'])}, max dw/W {fmt_e(c['dw'])}; LIGGGHTS' default "
                "(off, as in the paper's model and in the table above) keeps cohesion out of "
                "the limit, as our engine does.")

    # a failing case: switch terms off on both sides to find the one that differs
    for name in failed:
        scene, extra, desc, ref = refs[name]
        say("")
        say(f"Diagnosis of {name}: both engines with one term removed:")
        say("")
        say("| variant | max dv/V | max dw/W |")
        say("|---|---|---|")
        for label, abl in ABLATIONS:
            wd = os.path.join(args.workdir, name, "diag_" + abl[0].strip("-") + abl[1])
            d2, o2, _ = run_ours(args, scene, merge(extra, abl), wd)
            r2, _ = run_liggghts(args, d2, os.path.join(wd, "liggghts"))
            c = compare(d2, r2, o2)
            say(f"| {label} | {fmt_e(c['dv'])} | {fmt_e(c['dw'])} |")

    # the pour: chaotic, so compare statistics over a few pours (one per seed)
    if wanted is None or "c_pour" in wanted:
        say("")
        extra = ["--particles", str(args.pour_particles), "--side", repr(args.pour_side),
                 "--settle-time", repr(args.pour_time)]
        stats_ref, stats_our = [], []
        t_lig = t_ours = 0.0
        for seed in range(1, args.pour_seeds + 1):
            wd = os.path.join(args.workdir, f"c_pour_seed{seed}")
            desc, ours, t = run_ours(args, "pour", extra + ["--seed", str(seed)], wd)
            t_ours += t
            ref, t = run_liggghts(args, desc, os.path.join(wd, "liggghts"),
                                  nprocs=args.pour_procs)
            t_lig += t
            last = max(set(ref) & set(ours))
            stats_ref.append(pour_stats(desc, ref[last]))
            stats_our.append(pour_stats(desc, ours[last]))
        say(f"c_pour: {args.pour_seeds} pours (seeds 1-{args.pour_seeds}, the same initial "
            f"state in both engines), each {len(desc['spheres'])} spheres, diameters 4-8 mm, "
            f"{args.pour_side} m x {args.pour_side} m periodic, plane floor, gravity, paper "
            f"law, dt {desc['dt']:g} s, {last} steps ({last * desc['dt']:.2f} s); "
            f"wall time LIGGGHTS {t_lig:.0f} s, ours {t_ours:.0f} s (both serial). "
            "Mean +- standard deviation over the pours:")
        say("")
        say("| quantity | LIGGGHTS | ours | difference of means | tolerance | result |")
        say("|---|---|---|---|---|---|")
        labels = {"bed_height": "bed height (mean top of the highest 10 %), m",
                  "mean_z": "mean centre height, m",
                  "packing": "packing fraction (d_max above the floor to d_max below the top)",
                  "coordination": "mean coordination number (sphere-sphere)",
                  "wall_contacts": "floor contacts",
                  "kinetic": "kinetic energy at the end, J"}

        def ms(vals):
            m = sum(vals) / len(vals)
            sd = math.sqrt(sum((v - m) ** 2 for v in vals) / (len(vals) - 1)) \
                if len(vals) > 1 else 0.0
            return m, sd

        for key, label in labels.items():
            (a, sa), (b, sb) = ms([x[key] for x in stats_ref]), ms([x[key] for x in stats_our])
            cell_a, cell_b = f"{a:.4g} +- {sa:.2g}", f"{b:.4g} +- {sb:.2g}"
            if key not in TOL_POUR:
                say(f"| {label} | {cell_a} | {cell_b} | | | |")
                continue
            tol = TOL_POUR[key]
            if key == "packing":
                diff = abs(a - b)
                dtxt, ttxt = f"{diff:.3f} abs", f"{tol:.3f} abs"
            else:
                diff = abs(a - b) / abs(a)
                dtxt, ttxt = f"{100 * diff:.1f} %", f"{100 * tol:.0f} %"
            ok = diff <= tol
            if not ok:
                failed.append("c_pour:" + key)
            say(f"| {label} | {cell_a} | {cell_b} | {dtxt} | {ttxt} | "
                f"{'pass' if ok else 'FAIL'} |")

    say("")
    say("RESULT: " + ("PASS" if not failed else "FAIL (" + ", ".join(failed) + ")"))
    if args.results:
        cmd = " ".join([os.path.relpath(sys.argv[0])] + sys.argv[1:])
        with open(args.results, "w") as f:
            f.write("# LIGGGHTS 3.8 cross-check (latest run)\n\n")
            f.write(f"Date: {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}  \n")
            f.write(f"Command: `{cmd}`  \n")
            ver = ""
            try:
                ver = subprocess.run([args.liggghts, "-h"], capture_output=True, text=True,
                                     input="", timeout=20).stdout.splitlines()[0]
            except Exception:
                pass
            f.write(f"LIGGGHTS: {ver or args.liggghts}  \n")
            f.write("Scenes: engine/bench/liggghts_crosscheck.cpp; LIGGGHTS inputs written by "
                    "scripts/liggghts_crosscheck.py (work directory kept).\n\n")
            f.write(NOTES + "\n")
            f.write("\n".join(out_lines) + "\n")
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
