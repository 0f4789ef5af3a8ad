#!/usr/bin/env python3
"""ctest experiment_*: salamander-experiment's --jobs, signals, bad input and write-back.

    test_experiment.py MODE --tool EXP --config-dir SRC_CONFIG --work DIR

MODE:
  jobs_equal_serial  `gaits --quick --duration 2` with --jobs 1 and with --jobs 2 into two
                     directories: results.json byte-identical (it has no wall-clock field), every
                     trial summary equal but for real_time_factor (simulated / wall time, the one
                     timing field), every LCM log byte-identical.
  signals            `gaits --duration 3 --jobs 1`; once the first trial's summary is written and
                     the second trial is running, SIGINT (then, in a second run, SIGTERM) to the
                     tool's pid only. Expected: exit 130 / 143; the finished summary still on disk,
                     readable and unchanged; the running trial got the signal forwarded (its
                     summary says "interrupted"); results.json has gaits.interrupted, the signal
                     name and the finished trials; report.md says interrupted.
  bad_input          unknown NAME, --jobs 0, --jobs abc, --duration 0, --duration with turning,
                     --out below a regular file / on a regular file: exit 1, a message naming the
                     value and what was expected, and nothing written.
  write_back         imports the tool; write_back() on a copy of a turning config writes the chosen
                     strength; with WRITE_BACK = False it writes nothing. main() on `turning` (its
                     experiment replaced by a stub that writes back a strength): nothing written by
                     default nor with --no-write-back (a no-op kept for compatibility), the copy
                     written with --write-back; both flags together are exit 1.
  timeout            `gaits --quick --duration 1 --trial-timeout 10` through a wrapper simulator
                     (SALAMANDER_EXPERIMENT_SIM) that runs every trial with the step_hangs plugin
                     (tests/broken_plugins): it stands, and the trotting trial's step never returns
                     from 0.1 s on. Expected: exit 0 after about the timeout; the walking trial ok
                     but its duty factor, speed and feet-down fractions reported missing with the
                     summary's reason "window 1.00–1.00 s is empty: ..." (the issue's TypeError); the trotting
                     trial status timed_out in results.json (row and trial_problems) and report.md;
                     the simulator the wrapper started is gone (the process group was killed); a
                     stale "interrupted" results.json from an earlier run is replaced.

  cut_short          `swim_turn --quick` runs 3 s of the swimming-turn trial, whose stimulation ends
                     at 4 s: the turn claim is not measured (holds null) with the reason "not
                     measured: the run stops at 3 s, before the stimulation ends at 4 s", in
                     results.json and report.md; the speed claim and the trial's status are
                     still judged (issue 20 item 9).

Runs pass --no-write-back (a no-op) or nothing, and write only below DIR: no test writes into
config/trials/. Only processes started here are signalled, by pid.
"""
import argparse
import glob
import hashlib
import importlib.machinery
import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("mode", choices=["jobs_equal_serial", "signals", "bad_input", "write_back", "timeout", "cut_short"])
ap.add_argument("--tool", required=True)
ap.add_argument("--config-dir", required=True)
ap.add_argument("--work", required=True)
ap.add_argument("--sim", help="salamander-sim (timeout mode)")
ap.add_argument("--hang-plugin", help="the step_hangs plugin (timeout mode)")
A = ap.parse_args()
failures = []


def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg, flush=True)
    if not cond:
        failures.append(msg)
    return cond


def fresh(path):
    if os.path.exists(path):
        shutil.rmtree(path)
    return path


def run(args, timeout=900, env=None):
    cmd = [A.tool] + args
    print("$ " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout, env=env)
    print("  exit %d after %.1f s; stderr: %s" % (p.returncode, time.monotonic() - t0, p.stderr.strip()[-600:]),
          flush=True)
    return p


def load(path):
    with open(path) as f:
        return json.load(f)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def jobs_equal_serial():
    dirs = {}
    for jobs in (1, 2):
        d = fresh(os.path.join(A.work, "jobs%d" % jobs))
        p = run(["gaits", "--quick", "--duration", "2", "--no-write-back", "--jobs", str(jobs), "--out", d])
        check(p.returncode == 0, "--jobs %d exits 0 (got %d)" % (jobs, p.returncode))
        dirs[jobs] = d
    res = {j: os.path.join(d, "results.json") for j, d in dirs.items()}
    if not all(check(os.path.exists(f), "%s written" % f) for f in res.values()):
        return
    r1 = load(res[1])
    # Not two empty files: both gaits ran, each trial ok, with duty factors.
    for g in ("walking", "trotting"):
        trials = r1.get("gaits", {}).get(g, {}).get("trials", [])
        check(len(trials) == 1 and all(t["status"] == "ok" and t["duty_factor"] for t in trials),
              "serial results: one ok %s trial with duty factors" % g)
    check(r1.get("duration_override_s") == 2.0 and r1["gaits"]["duration_s"] == 2.0,
          "results record the 2 s --duration override")
    check(open(res[1], "rb").read() == open(res[2], "rb").read(),
          "results.json byte-identical for --jobs 1 and --jobs 2 (no timing field is excluded)")
    names = sorted(os.path.basename(f) for f in glob.glob(os.path.join(dirs[1], "trials", "*")))
    names2 = sorted(os.path.basename(f) for f in glob.glob(os.path.join(dirs[2], "trials", "*")))
    check(names == names2 and len(names) == 4, "same trial files (%s)" % names)
    for n in names:
        a, b = os.path.join(dirs[1], "trials", n), os.path.join(dirs[2], "trials", n)
        if n.endswith(".json"):
            ja, jb = load(a), load(b)
            ja.pop("real_time_factor", None)
            jb.pop("real_time_factor", None)
            check(ja == jb, "%s equal but for real_time_factor (wall-clock)" % n)
        else:
            check(digest(a) == digest(b), "%s byte-identical" % n)


def signals():
    for sig in (signal.SIGINT, signal.SIGTERM):
        d = fresh(os.path.join(A.work, sig.name.lower()))
        os.makedirs(d)
        cmd = [A.tool, "gaits", "--duration", "3", "--jobs", "1", "--no-write-back", "--out", d]
        print("$ " + " ".join(cmd), flush=True)
        err = open(os.path.join(d, "..", sig.name.lower() + ".stderr"), "w")
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        trials = os.path.join(d, "trials")
        first, first_data = None, None
        t0 = time.monotonic()
        # Wait for a finished (parseable) summary, then for the next trial's log to grow.
        while proc.poll() is None and time.monotonic() - t0 < 400:
            if first is None:
                for f in sorted(glob.glob(os.path.join(trials, "*.json"))):
                    try:
                        first_data = load(f)
                        first = f
                        break
                    except (OSError, ValueError):
                        pass  # being written
            else:
                logs = [f for f in glob.glob(os.path.join(trials, "*.lcmlog"))
                        if f != first[:-5] + ".lcmlog" and os.path.getsize(f) > 0]
                if logs:
                    break
            time.sleep(0.1)
        if not check(proc.poll() is None and first is not None,
                     "%s: a trial finished (%s) and the next one is running before the run ends"
                     % (sig.name, first and os.path.basename(first))):
            proc.kill()
            proc.wait()
            continue
        print("  %s: first trial %s done (status %s) after %.1f s; sending %s to pid %d"
              % (sig.name, os.path.basename(first), first_data.get("status"), time.monotonic() - t0, sig.name,
                 proc.pid), flush=True)
        ts = time.monotonic()
        os.kill(proc.pid, sig)
        try:
            rc = proc.wait(timeout=300)
        except subprocess.TimeoutExpired:
            proc.kill()
            rc = proc.wait()
        err.close()
        print("  exit %d %.1f s after the signal" % (rc, time.monotonic() - ts), flush=True)
        check(rc == 128 + sig, "%s: exit %d (got %d)" % (sig.name, 128 + sig, rc))
        check(first_data.get("status") == "ok", "%s: the first trial finished ok" % sig.name)
        check(os.path.exists(first) and load(first) == first_data,
              "%s: the finished trial's summary is still on disk, readable and unchanged" % sig.name)
        check(os.path.getsize(first[:-5] + ".lcmlog") > 0, "%s: its log is kept" % sig.name)
        statuses = {}
        for f in glob.glob(os.path.join(trials, "*.json")):
            try:
                statuses[os.path.basename(f)[:-5]] = load(f).get("status")
            except ValueError:
                statuses[os.path.basename(f)[:-5]] = "unreadable"
        check("interrupted" in statuses.values(),
              "%s: the running trial got the signal (its summary says interrupted): %s" % (sig.name, statuses))
        res = os.path.join(d, "results.json")
        rep = os.path.join(d, "report.md")
        if not check(os.path.exists(res) and os.path.exists(rep), "%s: results.json and report.md written" % sig.name):
            continue
        g = load(res).get("gaits", {})
        check(g.get("interrupted") is True and g.get("signal") == sig.name,
              "%s: results.json gaits.interrupted true, signal %s (got %s)" % (sig.name, sig.name,
                                                                              {k: g.get(k) for k in ("interrupted", "signal")}))
        fin = {t["name"]: t for t in g.get("finished_trials", [])}
        first_name = os.path.basename(first)[:-5]
        check(first_name in fin and fin[first_name]["status"] == "ok"
              and os.path.exists(os.path.join(d, fin[first_name]["summary"])),
              "%s: finished_trials lists %s (ok, its summary path exists)" % (sig.name, first_name))
        check(all(statuses.get(n) == "ok" for n in fin), "%s: finished_trials holds only finished trials" % sig.name)
        text = open(rep).read()
        check("gaits: interrupted (%s)" % sig.name in text and first_name in text,
              "%s: report.md says interrupted and lists %s" % (sig.name, first_name))


def bad_input():
    w = fresh(A.work)
    os.makedirs(w)
    blocker = os.path.join(w, "a-file")
    with open(blocker, "w") as f:
        f.write("not a directory\n")
    out = os.path.join(w, "out")
    cases = [
        ("unknown experiment", ["nosuch", "--out", out], ["nosuch", "gaits", "frequency", "turning", "swim_turn", "all"]),
        ("--jobs 0", ["gaits", "--jobs", "0", "--out", out], ["--jobs 0", ">= 1"]),
        ("--jobs -3", ["gaits", "--jobs", "-3", "--out", out], ["--jobs -3", ">= 1"]),
        ("--jobs abc", ["gaits", "--jobs", "abc", "--out", out], ["--jobs", "abc", "int"]),
        ("--duration 0", ["gaits", "--duration", "0", "--out", out], ["--duration 0", "> 0"]),
        ("--duration with turning", ["turning", "--duration", "2", "--no-write-back", "--out", out],
         ["--duration 2", "turning", "5 s"]),
        ("no --out", ["gaits"], ["--out"]),
        ("--trial-timeout -1", ["gaits", "--trial-timeout", "-1", "--out", out], ["--trial-timeout -1.0", "> 0"]),
        ("--trial-timeout abc", ["gaits", "--trial-timeout", "abc", "--out", out], ["--trial-timeout", "abc"]),
        ("--write-back with --no-write-back", ["turning", "--write-back", "--no-write-back", "--out", out],
         ["--write-back", "--no-write-back", "expected one of them"]),
        ("--out below a regular file", ["gaits", "--out", os.path.join(blocker, "sub")],
         [os.path.join(blocker, "sub"), "cannot write", "Not a directory", "expected a directory"]),
        ("--out is a regular file", ["gaits", "--out", blocker], [blocker, "cannot write", "expected a directory"]),
    ]
    for label, args, needles in cases:
        p = run(args, timeout=120)
        check(p.returncode == 1, "%s: exit 1 (got %d)" % (label, p.returncode))
        missing = [n for n in needles if n not in p.stderr]
        check(not missing, "%s: message names %s (missing %s)" % (label, needles, missing))
        check("Traceback" not in p.stderr, "%s: no Python traceback" % label)
        check(not os.path.exists(out), "%s: nothing written" % label)
    check(open(blocker).read() == "not a directory\n", "the regular file is untouched")
    if os.geteuid() != 0:
        ro = os.path.join(w, "read-only")
        os.makedirs(ro)
        os.chmod(ro, 0o555)
        p = run(["gaits", "--out", os.path.join(ro, "out")], timeout=120)
        check(p.returncode == 1 and "Permission denied" in p.stderr, "--out in a read-only directory: exit 1, says why")
    else:
        print("note: running as root, which may write into a read-only directory: that case is not "
              "run; the two regular-file cases above cover an --out that cannot be written")


def write_back():
    loader = importlib.machinery.SourceFileLoader("salamander_experiment", A.tool)
    spec = importlib.util.spec_from_loader("salamander_experiment", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    w = fresh(A.work)
    os.makedirs(os.path.join(w, "config", "trials"))
    src = os.path.join(A.config_dir, "trials", "walking-turn-both.yaml")
    dst = os.path.join(w, "config", "trials", "walking-turn-both.yaml")
    shutil.copy(src, dst)
    before = open(dst).read()
    check(os.path.realpath(mod.CONFIG_DIR) == os.path.realpath(A.config_dir),
          "the build-tree tool writes back into the source config/ by default (%s)" % mod.CONFIG_DIR)
    mod.CONFIG_DIR = os.path.join(w, "config")  # from here on only the copy can be written
    mod.WRITE_BACK = False
    check(mod.write_back("walking", "both", 0.3) is None and open(dst).read() == before,
          "--no-write-back (WRITE_BACK = False): nothing written, None returned")
    mod.WRITE_BACK = True
    path = mod.write_back("walking", "both", 0.3)
    after = open(dst).read()
    # It returns the file as the report shows it (relative to the folder holding config/).
    check(path is not None and os.path.realpath(os.path.join(w, path)) == os.path.realpath(dst),
          "write_back returns the file written (%s)" % path)
    bend, side = round(0.3 * mod.BEND_MAX, 6), round(0.3 * mod.SIDESTEP_MAX, 6)
    check(mod.BEND_MAX > 0 and mod.SIDESTEP_MAX > 0
          and "\n    bend_increment: %r\n" % bend in after and "\n    sidestep_amplitude: %r\n" % side in after,
          "strength 0.3 written as bend_increment %r (0.3 x BEND_MAX %g) and sidestep_amplitude %r (0.3 x SIDESTEP_MAX %g)"
          % (bend, mod.BEND_MAX, side, mod.SIDESTEP_MAX))
    strip = lambda t: [l for l in t.splitlines() if "bend_increment" not in l and "sidestep_amplitude" not in l]
    check(strip(after) == strip(before), "every other line unchanged")
    p = run(["--help"], timeout=60)
    check(p.returncode == 0 and all(f in p.stdout for f in ("--write-back", "--no-write-back", "--duration",
                                                              "--trial-timeout")),
          "--help documents --write-back, --no-write-back, --duration and --trial-timeout")
    # main() on turning, whose experiment is a stub that writes a strength back: the flags decide.
    mod.WRITE_BACK = False
    calls = []

    def stub(r, quick):
        calls.append(mod.WRITE_BACK)
        return {"written_to": mod.write_back("walking", "both", 0.7)}, ["stub"], []

    mod.EXPERIMENTS["turning"] = stub
    for flags, written in (([], False), (["--no-write-back"], False), (["--write-back"], True)):
        shutil.copy(src, dst)
        out = fresh(os.path.join(w, "out"))
        rc = mod.main(["turning", "--out", out] + flags)
        changed = open(dst).read() != open(src).read()
        res = load(os.path.join(out, "results.json"))
        check(rc == 0 and changed == written and (res["turning"]["written_to"] is not None) == written,
              "turning %s: exit 0 (got %s), config %s" % (" ".join(flags) or "(no flag)", rc,
                                                         "written" if written else "untouched"))
    check(calls == [False, False, True], "WRITE_BACK seen by the experiment: %s" % calls)


def cut_short():
    d = fresh(A.work)
    os.makedirs(d)
    p = run(["swim_turn", "--quick", "--jobs", "1", "--no-write-back", "--out", d], timeout=300)
    check(p.returncode == 0, "exit 0 (got %d): %s" % (p.returncode, p.stderr[-500:]))
    res_path, rep_path = os.path.join(d, "results.json"), os.path.join(d, "report.md")
    if not check(os.path.exists(res_path) and os.path.exists(rep_path), "results.json and report.md written"):
        return
    st = load(res_path).get("swim_turn", {})
    why = "not measured: the run stops at 3 s, before the stimulation ends at 4 s"
    claims = {c["claim"]: c for c in st.get("checks", [])}
    turn, speed = claims.get("turns at least 30°", {}), claims.get("swimming turn at 0.25–1 m/s", {})
    check(turn.get("holds", "absent") is None and turn.get("detail") == why,
          "the turn claim is not measured, with the reason: %s" % turn)
    check(isinstance(speed.get("holds"), bool), "the speed claim is still judged: %s" % speed)
    check(st.get("status") == "ok" and st.get("cut_short") == why, "status judged, cut_short recorded: %s / %s"
          % (st.get("status"), st.get("cut_short")))
    text = open(rep_path).read()
    check("| turns at least 30° | not measured | %s |" % why in text, "report.md gives the reason in the claims table")


def timeout():
    w = fresh(A.work)
    os.makedirs(w)
    pids = os.path.join(w, "sim-pids")
    wrapper = os.path.join(w, "hang-sim.sh")
    with open(wrapper, "w") as f:
        f.write("""#!/bin/sh
# Every trial with the step_hangs plugin: it stands; the trotting trial's step never returns from
# 0.1 s on. The cycle is the gaits' 500 ms (the plugin reports no frequency), so a 1 s trial has
# no complete cycle in its window, as in the issue. The simulator is a child of this shell (same
# process group), so only a kill of the whole group ends it. The simulator's own plugin watchdog
# is off (--plugin-timeout 0): this test is about the experiment's timeout.
fail=1000000
case "$*" in *"--config trotting"*) fail=0.1 ;; esac
"$REAL_SIM" "$@" --plugin-timeout 0 --controller "$HANG_SO" --set controller.step_hangs.fail_at_s=$fail \
    --set trial.cycle_period_s=0.5 &
echo "$! $*" >> "$PIDS"
wait $!
""")
    os.chmod(wrapper, 0o755)
    env = dict(os.environ, SALAMANDER_EXPERIMENT_SIM=wrapper, REAL_SIM=A.sim, HANG_SO=A.hang_plugin, PIDS=pids)
    d = os.path.join(w, "out")
    os.makedirs(d)
    with open(os.path.join(d, "results.json"), "w") as f:  # a stale file of an interrupted run
        json.dump({"gaits": {"interrupted": True, "signal": "SIGINT", "finished_trials": []}}, f)
    limit = 10.0
    t0 = time.monotonic()
    p = run(["gaits", "--quick", "--duration", "1", "--jobs", "1", "--trial-timeout", repr(limit), "--out", d],
            timeout=300, env=env)
    took = time.monotonic() - t0
    check(p.returncode == 0, "exit 0 (got %d)" % p.returncode)
    check("Traceback" not in p.stderr and "TypeError" not in p.stderr, "no Python traceback")
    check(limit <= took < limit + 120, "the run took %.1f s: the hung trial was stopped at its %g s limit" % (took, limit))
    check("trial gaits-trotting-seed1 timed out after 10 s" in p.stderr, "stderr warns of the timed-out trial")
    res_path, rep_path = os.path.join(d, "results.json"), os.path.join(d, "report.md")
    if not check(os.path.exists(res_path) and os.path.exists(rep_path), "results.json and report.md written"):
        return
    res = load(res_path)
    g = res.get("gaits", {})
    check("interrupted" not in g, "the stale interrupted results.json was replaced")
    walk = g.get("walking", {}).get("trials", [{}])[0]
    trot = g.get("trotting", {}).get("trials", [{}])[0]
    check(walk.get("status") == "ok", "the walking trial finished ok (%s)" % walk.get("status"))
    # The summary's own reason (its "undefined" object, docs/metrics.md), with the window's numbers.
    why = ("window 1.00–1.00 s is empty: the trial ends at 1.00 s, where the window starts "
           "(max(1 s, 2 cycles of 0.5 s) = 1.00 s)")
    check(walk.get("duty_factor") is None and walk.get("missing", {}).get("duty_factor") == why
          and walk["missing"].get("speed_m_s") == why and walk["missing"].get("support_fraction") == why,
          "the walking row names its missing metrics and why: %s" % walk.get("missing"))
    check(trot.get("status") == "timed_out", "the trotting row has status timed_out (%s)" % trot.get("status"))
    check("the trial timed out after 10 s" in trot.get("missing", {}).get("duty_factor", ""),
          "the trotting row's metrics are missing because it timed out: %s" % trot.get("missing"))
    probs = res.get("trial_problems", [])
    check(len(probs) == 1 and probs[0]["name"] == "gaits-trotting-seed1" and probs[0]["status"] == "timed_out",
          "results.json trial_problems lists the timed-out trial: %s" % probs)
    claims = {c["claim"]: c for c in g.get("checks", [])}
    check(claims and all(c["holds"] is None for c in claims.values()), "claims without a value are not measured")
    text = open(rep_path).read()
    check("## Trials that did not finish" in text and "| gaits-trotting-seed1 | timed_out |" in text,
          "report.md lists the timed-out trial")
    check("`gaits-walking-seed1`: duty factor, speed, feet-down fractions missing: " + why in text,
          "report.md says which metrics the walking trial lacks and why")
    # The simulator the wrapper started for the hung trial is gone: the group was killed.
    lines = [l.split(" ", 1) for l in open(pids).read().splitlines()]
    hung = [int(pid) for pid, args in lines if "--config trotting" in args]
    check(len(lines) == 2 and len(hung) == 1, "the wrapper started two simulators, one trotting: %s" % lines)
    for pid in hung:
        try:
            with open("/proc/%d/stat" % pid) as f:
                alive = f.read().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie is dead, not yet reaped
        except OSError:
            alive = False
        if alive:  # only our own child's child: clean up, then fail
            os.kill(pid, signal.SIGKILL)
        check(not alive, "the hung simulator (pid %d) was killed with its process group" % pid)


{"jobs_equal_serial": jobs_equal_serial, "signals": signals, "bad_input": bad_input,
 "write_back": write_back, "timeout": timeout, "cut_short": cut_short}[A.mode]()
print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
