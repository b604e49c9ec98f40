#!/usr/bin/env python3
"""Chaos checks of `campaign run` (issue #16): what a kill, a stopped worker, a full disk or a
second coordinator does to a campaign. scripts/chaos.sh runs it; the `chaos` CTest label runs
a small version (tests/chaos/CMakeLists.txt).

  kills      SIGKILL the coordinator and/or its workers at --kills moments drawn from --seed,
             one of them inside a database commit and one inside a checkpoint's write (both by
             tests/chaos/kill_at_write.c, loaded with LD_PRELOAD), resuming with `campaign run`
             after each; then the stored metrics, series samples and beds must equal an
             uninterrupted campaign's, bit for bit, with no row lost or doubled and no run
             simulated again after a worker finished it.
  stopped    SIGSTOP a worker: --timeout must end it, record the run failed with the reason,
             and let the campaign go on; --retry-failed then finishes it.
  full-disk  a small tmpfs as the work folder (root only, else exit 77: skipped): the campaign
             fails with a reason naming the file, and the database keeps every earlier row.
  race       two `campaign run` on one database (or work folder) started at the same moment:
             one refuses, naming the other, and no run is ever started twice.

Every check prints what it did and ends with "chaos <check>: PASS" or a list of failures (exit 1).
Replaying a failure: the same --seed (printed first) draws the same moments and kinds.
"""
import argparse
import os
import random
import shutil
import signal
import sqlite3
import subprocess
import sys
import time

SKIP = 77  # CTest's SKIP_RETURN_CODE for the checks that need root


class Failures:
    def __init__(self, check):
        self.check, self.items = check, []

    def expect(self, ok, what):
        if not ok:
            self.items.append(what)
            print(f"  FAIL: {what}", flush=True)
        return ok

    def verdict(self):
        if self.items:
            print(f"chaos {self.check}: FAILED ({len(self.items)})", flush=True)
            return 1
        print(f"chaos {self.check}: PASS", flush=True)
        return 0


class Campaign:
    """The campaign executable on one study and preset, with the pool options every check shares."""

    def __init__(self, a):
        self.exe, self.study, self.preset = a.campaign, a.study, a.preset
        self.shim, self.jobs = a.shim, a.jobs
        self.checkpoint_interval = a.checkpoint_interval

    def argv(self, db, work, *extra):
        return [self.exe, "run", self.study, "--preset", self.preset, "-j", str(self.jobs), "-t", "1",
                "--db", db, "--work-dir", work, "--quiet-progress",
                "--checkpoint-interval", str(self.checkpoint_interval), *extra]

    def start(self, db, work, log, *extra, env=None):
        full = dict(os.environ, OMP_WAIT_POLICY="PASSIVE", **(env or {}))
        with open(log, "w") as out:
            return subprocess.Popen(self.argv(db, work, *extra), stdout=out, stderr=subprocess.STDOUT, env=full)

    def injected(self, pattern, write, mark):
        """The environment that kills the first process of the tree to reach `write` into `pattern`."""
        return {"LD_PRELOAD": self.shim, "WHEELSOIL_KILL_AT_WRITE": f"{pattern}:{write}", "WHEELSOIL_KILL_MARK": mark}


# --- what the processes and the database say -----------------------------------------------------

def cmdline(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().split(b"\0")
    except OSError:
        return []


def workers(coordinator):
    """(pid, 'run <id>' or 'bed <scene>') of each live worker of the coordinator."""
    try:
        with open(f"/proc/{coordinator}/task/{coordinator}/children") as f:
            pids = [int(p) for p in f.read().split()]
    except OSError:
        return []
    out = []
    for pid in pids:
        args = [a.decode() for a in cmdline(pid)]
        if len(args) > 3 and args[1] == "worker":
            what = args[args.index("--id") + 1] if "--id" in args else os.path.basename(args[3])
            out.append((pid, f"{args[2]} {what}"))
    return out


def query(db, sql, args=()):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return con.execute(sql, args).fetchall()
    finally:
        con.close()


def stored(db, study, preset):
    """What a finished campaign of the study and preset keeps, as comparable rows."""
    runs = "SELECT run_id FROM study_runs WHERE study = ? AND preset = ?"
    key = (study, preset)
    return {
        # wall-clock quantities differ between any two campaigns; everything else is bit for bit
        "metrics": query(db, f"SELECT run_id, quantity, statistic, value FROM metrics WHERE run_id IN ({runs}) "
                             "AND quantity NOT LIKE '%wall%' ORDER BY 1, 2, 3", key),
        "series": query(db, f"SELECT run_id, row, source_rows, time, x, z, drawbar_pull, torque, sinkage, slip "
                            f"FROM series_samples WHERE run_id IN ({runs}) ORDER BY 1, 2", key),
        "status": query(db, f"SELECT id, status FROM runs WHERE id IN ({runs}) ORDER BY 1", key),
        "beds": query(db, f"SELECT key, particles, frozen, bulk_density FROM beds WHERE key IN "
                          f"(SELECT bed_key FROM runs WHERE id IN ({runs})) ORDER BY 1", key),
        "study_runs": query(db, "SELECT run_id, label, position FROM study_runs WHERE study = ? AND preset = ? "
                                "ORDER BY position", key),
    }


def study_name(c):
    with open(c.study) as f:
        for line in f:
            if line.startswith("study:"):
                return line.split(":", 1)[1].strip()
    raise SystemExit(f"{c.study}: no 'study:' line")


def integrity(db):
    return query(db, "PRAGMA integrity_check")[0][0]


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def read(path):
    try:
        with open(path, errors="replace") as f:
            return f.read()
    except OSError:
        return ""


def reference(c, base):
    """An uninterrupted campaign (kept between checks of one invocation): its folder and wall seconds."""
    ref = os.path.join(base, "reference")
    db, work = os.path.join(ref, "campaign.db"), os.path.join(ref, "work")
    if os.path.exists(os.path.join(ref, "seconds")):
        return ref, float(read(os.path.join(ref, "seconds")))
    fresh(ref)
    t0 = time.monotonic()
    rc = c.start(db, work, os.path.join(ref, "out.txt")).wait()
    seconds = time.monotonic() - t0
    if rc != 0:
        raise SystemExit(f"chaos: the uninterrupted campaign failed (exit {rc}): {ref}/out.txt")
    with open(os.path.join(ref, "seconds"), "w") as f:
        f.write(f"{seconds:.2f}")
    print(f"reference: uninterrupted in {seconds:.1f} s ({ref})", flush=True)
    return ref, seconds


def compare(f, got, want, what):
    f.expect(want["metrics"] and want["series"], f"{what}: the uninterrupted campaign stored no metrics or series")
    print(f"  {what}: compared {len(want['metrics'])} metric rows, {len(want['series'])} series samples, "
          f"{len(want['status'])} runs, {len(want['beds'])} beds with the uninterrupted campaign's", flush=True)
    for table in want:
        f.expect(got[table] == want[table],
                 f"{what}: {table} differ from the uninterrupted campaign's ({len(got[table])} rows, "
                 f"{len(want[table])} expected)")
    f.expect(all(s == "done" for _, s in got["status"]), f"{what}: runs not done: "
             f"{[r for r, s in got['status'] if s != 'done']}")
    keys = [(r, q, s) for r, q, s, _ in got["metrics"]]
    f.expect(len(keys) == len(set(keys)), f"{what}: a metric row is stored twice")


def never_rerun_after_done(f, work, outputs):
    """No worker simulated a run after a worker had finished it (its log.txt, appended by every
    coordinator), and no coordinator started a run after one had reported it done."""
    runs = os.path.join(work, "runs")
    for rid in sorted(os.listdir(runs)) if os.path.isdir(runs) else []:
        done = False
        for line in read(os.path.join(runs, rid, "log.txt")).splitlines():
            if line.startswith("outcome: done"):
                done = True
            elif line.startswith(f"run {rid}: "):
                f.expect(not done, f"run {rid}: a worker simulated it again after it was done (log.txt)")
    done = set()
    for text in outputs:
        for line in text.splitlines():
            words = line.split()
            if len(words) >= 3 and words[0] == "run" and words[2] == "started:":
                f.expect(words[1] not in done, f"run {words[1]}: started again after it was reported done")
            if len(words) >= 3 and words[0] == "run" and words[2] == "done":
                f.expect(words[1] not in done, f"run {words[1]}: reported done twice")
                done.add(words[1])


# --- the checks ----------------------------------------------------------------------------------

def plan_kills(rng, kills):
    """The kills: (kind, write index or a fraction of the next delay). Two inside the first half are injected."""
    injected = rng.sample(range(max(2, kills // 2)), 2)
    plan = []
    for i in range(kills):
        if i == injected[0]:
            plan.append(("commit", rng.randint(1, 30)))      # the n-th write into the database's WAL
        elif i == injected[1]:
            plan.append(("checkpoint", rng.randint(1, 40)))  # the n-th write into a checkpoint being written
        else:
            kind = rng.choice(["coordinator", "coordinator", "coordinator+workers", "worker"])
            plan.append((kind, round(rng.uniform(0.02, 1.0), 3)))
    return plan


def done_runs(db):
    """Runs done so far (0 before the schema is there)."""
    try:
        return query(db, "SELECT COUNT(*) FROM runs WHERE status = 'done'")[0][0]
    except sqlite3.Error:
        return 0


def wait_for(predicate, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.01)
    return predicate()


def check_kills(c, a):
    f = Failures("kills")
    ref, ref_seconds = reference(c, a.dir)
    rng = random.Random(a.seed)
    plan = plan_kills(rng, a.kills)
    d = fresh(os.path.join(a.dir, "kills"))
    db, work = os.path.join(d, "campaign.db"), os.path.join(d, "work")
    print(f"kills: {a.kills} (seed {a.seed}): {plan}", flush=True)
    t0 = time.monotonic()
    proc, session, outputs, survived, table = None, 0, [], 0, []

    def begin(env=None):
        nonlocal proc, session
        session += 1
        log = os.path.join(d, f"session-{session:02d}.txt")
        outputs.append(log)
        proc = c.start(db, work, log, env=env)
        return time.monotonic()

    total = len(stored(os.path.join(ref, "campaign.db"), study_name(c), c.preset)["status"])
    started = None
    for i, (kind, value) in enumerate(plan, 1):
        mark = os.path.join(d, f"mark-{i:02d}")
        if kind in ("commit", "checkpoint") or proc is None or proc.poll() is not None:
            if proc is not None and proc.poll() is not None:
                proc = None
            if proc is not None:  # an injected kill needs a session armed from its start: Ctrl-C, not a kill
                proc.send_signal(signal.SIGTERM)  # (before its handler is set, SIGTERM ends it outright)
                rc = proc.wait()
                f.expect(rc in (130, -signal.SIGTERM), f"a coordinator stopped with SIGTERM exited {rc}")
            pattern = {"commit": ".db-wal", "checkpoint": "checkpoint.h5.partial."}.get(kind)
            started = begin(c.injected(pattern, value, mark) if pattern else None)
        if kind == "commit":
            rc = proc.wait(timeout=600)
            hit = read(mark).split()
            ok = rc == -signal.SIGKILL and len(hit) == 3 and hit[2].endswith(".db-wal")
            f.expect(ok, f"kill {i}: the coordinator did not die at WAL write {value} (exit {rc}, mark {hit})")
            table.append((i, session, "coordinator inside a commit", f"WAL write {value}, "
                          f"{time.monotonic() - started:.2f} s into the session", []))
            survived += ok
            continue
        if kind == "checkpoint":
            ok = wait_for(lambda: os.path.exists(mark) or proc.poll() is not None, 600) and os.path.exists(mark)
            hit = read(mark).split()
            ok = ok and len(hit) == 3 and ".partial." in hit[2]
            f.expect(ok, f"kill {i}: no worker died at checkpoint write {value} (mark {hit})")
            table.append((i, session, "worker inside a checkpoint's write",
                          f"write {value} of {os.path.relpath(hit[2], work) if ok else '?'}, "
                          f"{time.monotonic() - started:.2f} s into the session", []))
            survived += ok
            continue
        # the delay: its fraction of half the uninterrupted time left per kill left, so that the
        # campaign is still going at the last kill even on a machine twice as fast as it was then
        left = 1 - done_runs(db) / total
        delay = max(0.05, value * left * ref_seconds / (2 * (a.kills - i + 1)))
        time.sleep(delay)
        if proc.poll() is not None:
            f.expect(False, f"kill {i}: the campaign ended (exit {proc.returncode}) before the kill at {delay:.2f} s")
            break
        if kind == "worker" and not wait_for(lambda: bool(workers(proc.pid)), 5):
            kind = "coordinator"  # no worker to kill at this moment
        victims = workers(proc.pid)
        if kind == "worker" and not victims:
            kind = "coordinator"  # it ended in between
        if kind == "worker":
            pid, what = rng.choice(victims)
            os.kill(pid, signal.SIGKILL)
            table.append((i, session, "one worker", f"{time.monotonic() - started:.2f} s", [what]))
            survived += 1
            continue
        os.kill(proc.pid, signal.SIGKILL)
        if kind == "coordinator+workers":
            for pid, _ in victims:
                os.kill(pid, signal.SIGKILL)
        rc = proc.wait()
        f.expect(rc == -signal.SIGKILL, f"kill {i}: the coordinator exited {rc}, not by the kill")
        table.append((i, session, kind, f"{time.monotonic() - started:.2f} s",
                      [w for _, w in victims] if kind == "coordinator+workers" else []))
        survived += 1
        proc = None
    if proc is not None and proc.poll() is None:
        proc.wait()
    rc = c.start(db, work, os.path.join(d, "final.txt")).wait()
    outputs.append(os.path.join(d, "final.txt"))
    f.expect(rc == 0, f"the last `campaign run` exited {rc} (final.txt)")
    again = c.start(db, work, os.path.join(d, "again.txt")).wait()
    f.expect(again == 0 and " 0 to run" in read(os.path.join(d, "again.txt")),
             "a `campaign run` after the last found something to run")
    seconds = time.monotonic() - t0
    for i, s, kind, when, what in table:
        print(f"  kill {i:2d} (session {s:2d}): {kind:36s} at {when}{'  ' + ', '.join(what) if what else ''}")
    f.expect(integrity(db) == "ok", f"integrity_check: {integrity(db)}")
    name = study_name(c)
    compare(f, stored(db, name, c.preset), stored(os.path.join(ref, "campaign.db"), name, c.preset), "kills")
    never_rerun_after_done(f, work, [read(o) for o in outputs])
    resumed = query(db, "SELECT COUNT(*) FROM runs WHERE resumed_from_step > 0")[0][0]
    print(f"kills survived: {survived} of {a.kills}; {session} sessions; {resumed} run(s) ended resumed from a "
          f"checkpoint; {seconds:.0f} s (uninterrupted: {ref_seconds:.0f} s)", flush=True)
    f.expect(survived == a.kills, f"only {survived} of {a.kills} kills landed")
    return f.verdict()


def check_stopped(c, a):
    f = Failures("stopped")
    ref, _ = reference(c, a.dir)
    d = fresh(os.path.join(a.dir, "stopped"))
    db, work = os.path.join(d, "campaign.db"), os.path.join(d, "work")
    t0 = time.monotonic()
    proc = c.start(db, work, os.path.join(d, "out.txt"), "--timeout", str(a.timeout))
    def simulating():  # a worker whose run has begun its steps (its stop handler set)
        return [w for w in workers(proc.pid) if w[1].startswith("run ") and
                "\nprogress " in read(os.path.join(work, "runs", w[1].split()[1], "log.txt"))]

    if not f.expect(wait_for(lambda: bool(simulating()) or proc.poll() is not None, 300) and simulating(),
                    "no worker ran a run"):
        proc.kill()
        return f.verdict()
    pid, what = simulating()[0]
    rid = what.split()[1]
    os.kill(pid, signal.SIGSTOP)
    stopped_at = time.monotonic()
    print(f"stopped: SIGSTOP to the worker of run {rid} (pid {pid}); --timeout {a.timeout}", flush=True)

    def failed():
        try:
            return query(db, "SELECT status FROM runs WHERE id = ?", (rid,))[0][0] == "failed"
        except sqlite3.Error:
            return False
    wait_for(lambda: failed() or proc.poll() is not None, a.timeout + 600)
    held = time.monotonic() - stopped_at
    rc = proc.wait(timeout=3600)
    seconds = time.monotonic() - t0
    f.expect(rc == 1, f"campaign run exited {rc}, not 1 (a run failed)")
    err = query(db, "SELECT status, error FROM runs WHERE id = ?", (rid,))
    print(f"  run {rid}: {err}, recorded {held:.1f} s after the SIGSTOP; campaign ended after {seconds:.0f} s",
          flush=True)
    f.expect(err and err[0][0] == "failed" and "timeout" in (err[0][1] or ""),
             f"run {rid} is not recorded failed with its timeout: {err}")
    others = query(db, "SELECT COUNT(*) FROM runs WHERE id != ? AND status != 'done'", (rid,))[0][0]
    f.expect(others == 0, f"{others} other run(s) did not finish: the campaign did not go on")
    # continued by the coordinator at its timeout, it writes its checkpoint and ends at once, well
    # within the 30 s after which a worker that ignores SIGTERM is killed
    f.expect(held < a.timeout + 20, f"the stopped worker was recorded failed only {held:.0f} s after it stopped")
    rc = c.start(db, work, os.path.join(d, "retry.txt"), "--retry-failed").wait()
    f.expect(rc == 0, f"--retry-failed exited {rc}")
    print(f"  --retry-failed: {[l for l in read(os.path.join(d, 'retry.txt')).splitlines() if rid in l][-1:]}")
    resumed = query(db, "SELECT resumed_from_step FROM runs WHERE id = ?", (rid,))[0][0]
    f.expect(resumed > 0, "--retry-failed did not resume the timed-out run from the checkpoint it wrote")
    name = study_name(c)
    compare(f, stored(db, name, c.preset), stored(os.path.join(ref, "campaign.db"), name, c.preset), "stopped")
    return f.verdict()


def variant_study(c, path, prefix):
    """A copy of the study under another name with one more slip (so runs the uninterrupted campaign has not)."""
    with open(c.study) as src, open(path, "w") as out:
        out.write(src.read().replace("study: ", f"study: {prefix}", 1).replace("drive.slip: [", "drive.slip: [0.6, "))
    return path


def dump(db, tables):
    return {t: query(db, f"SELECT * FROM {t} ORDER BY 1, 2") for t in tables}


def check_full_disk(c, a):
    if os.geteuid() != 0:
        print("chaos full-disk: skipped: mounting a tmpfs needs root")
        return SKIP
    f = Failures("full-disk")
    ref, _ = reference(c, a.dir)
    d = fresh(os.path.join(a.dir, "full-disk"))
    db = os.path.join(d, "campaign.db")
    # the earlier rows: the uninterrupted campaign's; then a study with runs it has not (one more slip)
    shutil.copy(os.path.join(ref, "campaign.db"), db)
    full = Campaign(a)
    full.study = variant_study(c, os.path.join(d, "other.yaml"), "full_disk_")
    # a checkpoint at every sample, whatever the machine's speed: without one the largest
    # size holds every file
    full.checkpoint_interval = 1e-6
    tables = ["studies", "runs", "study_runs", "run_params", "metrics", "series_samples", "beds"]
    before = dump(db, tables)
    # each size fills up at another file: the bed, the coordinator's scene, the outcome, a checkpoint
    for size in a.tmpfs.split(","):
        work = os.path.join(d, f"work-{size}")
        os.makedirs(work)
        if subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "chaos-full", work]).returncode != 0:
            print("chaos full-disk: skipped: cannot mount a tmpfs here")
            return SKIP
        try:
            log = os.path.join(d, f"out-{size}.txt")
            rc = full.start(db, work, log, "--retry-failed").wait(timeout=900)  # the last size's failure too
        finally:
            subprocess.run(["umount", "-l", work])
        out = read(log)
        print(f"full-disk: a tmpfs of {size} as the work folder: campaign run exited {rc}", flush=True)
        for line in out.splitlines():
            if "No space left" in line or "FAILED" in line or line.startswith("campaign run:"):
                print(f"  {line[:240]}{' ...' if len(line) > 240 else ''}")
        f.expect(rc != 0, f"{size}: campaign run exited 0 on a full disk")
        f.expect("No space left on device" in out and work in out,
                 f"{size}: no message names a file in the work folder and 'No space left on device'")
        failed = query(db, "SELECT id, error FROM runs WHERE status = 'failed'")
        for rid, error in failed:  # a run not started again (the coordinator stopped first) keeps its last reason
            f.expect(error and "No space left on device" in error and d in error,
                     f"{size}: run {rid} failed without naming the full file: {error}")
        f.expect(integrity(db) == "ok", f"{size}: integrity_check: {integrity(db)}")
        after = dump(db, tables)
        for t in tables:
            f.expect(set(before[t]) <= set(after[t]), f"{size}: {t}: earlier rows changed or lost")
    return f.verdict()


def check_race(c, a):
    f = Failures("race")
    d = fresh(os.path.join(a.dir, "race"))
    # both on a database that does not exist yet, then on one that does; the same database and work
    # folder, the same database only, the same work folder only
    layouts = [("same database and work folder", "a.db", "work", "a.db", "work"),
               ("same database", "b.db", "work-b1", "b.db", "work-b2"),
               ("same work folder", "c1.db", "work-c", "c2.db", "work-c")]
    for trial in range(a.races):
        name, db1, w1, db2, w2 = layouts[trial % len(layouts)]
        t = fresh(os.path.join(d, f"trial-{trial}"))
        p = lambda x: os.path.join(t, x)
        r = c
        if trial >= len(layouts):  # later rounds: an existing database (the uninterrupted one) and new runs
            for db in {db1, db2}:
                shutil.copy(os.path.join(reference(c, a.dir)[0], "campaign.db"), p(db))
            r = Campaign(a)
            r.study = variant_study(c, p("variant.yaml"), "race_")
        one = r.start(p(db1), p(w1), p("one.txt"))
        two = r.start(p(db2), p(w2), p("two.txt"))
        first = None
        while first is None:
            for proc, log in ((one, "one.txt"), (two, "two.txt")):
                if proc.poll() is not None:
                    first = (proc, log)
                    break
            time.sleep(0.01)
        loser, log = first
        winner = two if loser is one else one
        text = read(p(log))
        # "(host ..., pid ...)" once the holder has written its line, which follows its lock
        refused = loser.returncode == 1 and "another `campaign run`" in text and "is using the" in text
        f.expect(refused, f"trial {trial} ({name}): the first to end exited {loser.returncode}: {text.strip()[:400]}")
        if trial < a.races - 1:
            winner.send_signal(signal.SIGTERM)  # the last trial's winner runs the study to its end
        rc = winner.wait()
        starts = {}
        for w in {w1, w2}:
            runs = os.path.join(t, w, "runs")
            for rid in os.listdir(runs) if os.path.isdir(runs) else []:
                starts[rid] = starts.get(rid, 0) + read(os.path.join(runs, rid, "log.txt")).count(f"run {rid}: ")
        twice = [r for r, n in starts.items() if n > 1]
        f.expect(not twice, f"trial {trial} ({name}): runs started twice: {twice}")
        print(f"race {trial} ({name}{', existing database' if trial >= len(layouts) else ''}): the second refused: "
              f"{refused}; the first exited {rc}; {len(starts)} run(s) started, none twice: {not twice}", flush=True)
    return f.verdict()


CHECKS = {"kills": check_kills, "stopped": check_stopped, "full-disk": check_full_disk, "race": check_race}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("checks", nargs="*", help=f"which checks: {', '.join(CHECKS)} (default: all)")
    p.add_argument("--campaign", default=os.path.join(root, "build/release/campaign/campaign"))
    p.add_argument("--shim", default=os.path.join(root, "build/release/tests/chaos/libkill_at_write.so"),
                   help="tests/chaos/kill_at_write.c, built")
    p.add_argument("--study", default=os.path.join(root, "studies/rough_terrain.yaml"))
    p.add_argument("--preset", default="smoke")
    p.add_argument("--dir", default="/tmp/wheelsoil-chaos", help="scratch folder (emptied)")
    p.add_argument("--kills", type=int, default=20)
    p.add_argument("--seed", type=int, default=None, help="the moments' seed (default: from the clock; printed)")
    p.add_argument("-j", "--jobs", type=int, default=2)
    p.add_argument("--checkpoint-interval", type=float, default=0.02,
                   help="wall seconds (campaign run's option); well under a smoke run (0.2 s on a fast machine), "
                        "so that the kill inside a checkpoint's write finds one being written")
    p.add_argument("--timeout", type=float, default=20, help="stopped: campaign run --timeout")
    p.add_argument("--tmpfs", default="8k,44k,60k,100k,300k",
                   help="full-disk: the tmpfs sizes, one campaign each (the defaults fill up at the smoke bed, "
                        "the coordinator's scene file, the outcome, the series and a checkpoint)")
    p.add_argument("--races", type=int, default=6, help="race: trials")
    a = p.parse_args()
    for name in a.checks:
        if name not in CHECKS:
            p.error(f"no check {name!r}: {', '.join(CHECKS)}")
    if a.seed is None:
        a.seed = int(time.time()) % 100000
    for path in (a.campaign, a.shim, a.study):
        if not os.path.exists(path):
            raise SystemExit(f"chaos: {path}: no such file (build first: cmake --build --preset release)")
    a.campaign, a.shim, a.study = map(os.path.abspath, (a.campaign, a.shim, a.study))
    print(f"chaos: seed {a.seed} (replay: --seed {a.seed}); {a.study} --preset {a.preset}; {a.dir}", flush=True)
    os.makedirs(a.dir, exist_ok=True)
    shutil.rmtree(os.path.join(a.dir, "reference"), ignore_errors=True)
    c = Campaign(a)
    codes = [CHECKS[name](c, a) for name in (a.checks or list(CHECKS))]
    if any(code not in (0, SKIP) for code in codes):
        return 1
    return SKIP if codes and all(code == SKIP for code in codes) else 0


if __name__ == "__main__":
    sys.exit(main())
