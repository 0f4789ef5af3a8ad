#!/usr/bin/env python3
"""ctest bench_guard (tests/bench_guard.cmake): bench/guard.py, the implicit stepper's accuracy
guards (docs/performance.md, "Accuracy guards of the implicit stepper").

  1. hashing: a changed model or trial value changes the key, a comment edit does not
  2. keying through the real simulator: stored references turn stale when the model or the trial
     changes, not when a comment does; check then exits 2 naming the command that remakes them
  3. the guard arithmetic on synthetic data: a pass and a fail on every bound of both guards, the
     two-sample SE and the 2-SE figure printed, the early-stop rules
  4. error paths: unknown trial, missing reference, a candidate --set the simulator refuses,
     --quick, a self-test that would write into bench/references -> exit 2
  5. one real self-test run (--duration 0.3): says it is NOT a guard verdict, keeps its
     references under the build tree, and a second run reuses them

usage: test_guard.py --build-dir BUILD [--only NAME,...]
"""
import argparse
import contextlib
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import guard  # noqa: E402

FAILS = []


def check(cond, what):
    if cond:
        print(f"   ok   {what}")
    else:
        print(f"   FAIL {what}")
        FAILS.append(what)
    return cond


def run_guard(args, build, via_run_sh=False):
    cmd = (["bash", os.path.join(ROOT, "bench", "run.sh"), "guard"] if via_run_sh
           else [sys.executable, os.path.join(ROOT, "bench", "guard.py")]) + list(args) + ["--build-dir", build]
    env = dict(os.environ, BENCH_PYTHON=sys.executable)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env, cwd=ROOT)
    return p.returncode, p.stdout


def show(out, n=25):
    lines = out.strip().splitlines()
    print("      | " + "\n      | ".join(lines[-n:]))


# ---------------------------------------------------------------------------------- 1
PRINT_CONFIG = """# trial: /somewhere/config/trials/walking.yaml
trial:
  environment: ground
  duration_s: 10.0
  seed: 0
controller:
  plugin: prescribed
  prescribed:
    frequency_Hz: 2.0
simulation: {integrator: semi_explicit_euler2, accuracy: 1e-05}
# controller 'prescribed' from /somewhere/build/plugins-out/prescribed.so, parameters with defaults:
#   gait: walking
#   frequency_Hz: 2.0
# model: /somewhere/config/model/salamander.yaml
#   # the model
#   body:
#     mass_g: 2.00   # a comment
#     name: "a # not a comment"
#
#   ground:
#     transition_velocity_m_s: 0.01
"""


def test_hashing():
    print("\n-- 1. hashing the inputs")
    m0, t0 = guard.input_hashes(PRINT_CONFIG)
    m, t = guard.input_hashes(PRINT_CONFIG.replace("# a comment", "# another comment, longer")
                              .replace("#   # the model", "#   # the model, edited\n#   # a new comment line"))
    check((m, t) == (m0, t0), "a model comment edit (inline and whole-line) keeps both hashes")
    m, t = guard.input_hashes(PRINT_CONFIG.replace("/somewhere", "/elsewhere"))
    check((m, t) == (m0, t0), "the printed paths are not hashed")
    m, t = guard.input_hashes(PRINT_CONFIG.replace("transition_velocity_m_s: 0.01", "transition_velocity_m_s: 0.03"))
    check(m != m0 and t == t0, "a model value change changes the model hash only")
    m, t = guard.input_hashes(PRINT_CONFIG.replace('"a # not a comment"', '"a # not a comment!"'))
    check(m != m0, "a '#' inside quotes is text, not a comment")
    m, t = guard.input_hashes(PRINT_CONFIG.replace("    frequency_Hz: 2.0", "    frequency_Hz: 2.5"))
    check(m == m0 and t != t0, "a trial value change changes the trial hash only")
    m, t = guard.input_hashes(PRINT_CONFIG.replace("#   gait: walking", "#   gait: trotting"))
    check(t != t0, "a plugin default (printed by --print-config) is part of the trial hash")
    k = guard.reference_key(m0, t0, guard.REFERENCES["1e-5"], 10.0)
    check(guard.key_differences(k, dict(k)) == [], "the same key has no differences")
    d = guard.key_differences(k, guard.reference_key(m0, t0, guard.REFERENCES["1e-5"], 5.0))
    check(len(d) == 1 and "duration" in d[0], f"another duration is named: {d}")
    d = guard.key_differences(k, guard.reference_key(m0, t0, guard.REFERENCES["5e-6"], 10.0))
    check(len(d) == 1 and "--set list" in d[0], f"another --set list is named: {d}")
    try:
        guard.input_hashes("trial:\n  seed: 0\n")
        check(False, "a --print-config without a model block is refused")
    except guard.GuardInputError:
        check(True, "a --print-config without a model block is refused")
    check(guard.scrub("error in /home/someone/src/config/trials/walking.yaml:3: bad") == "error in walking.yaml:3: bad",
          "stored stderr keeps no machine path")


# ---------------------------------------------------------------------------------- 2
def synthetic_refs(build, cfg, refdir, trial, seeds, settings):
    """Writes valid reference files (keys from the real simulator, made-up metrics)."""
    work = os.path.join(os.path.dirname(refdir), "keywork")
    sim = guard.Simulator(build, work, cfg)
    sim.snapshot([trial])
    dur, _ = sim.trial_facts(trial)
    for s in settings:
        key, _ = sim.key(trial, guard.REFERENCES[s], dur)
        for seed in seeds:
            guard.write_ref(refdir, trial, s, seed, key, metrics(seed=seed), {"date": "test"})


def test_keying(build, work):
    print("\n-- 2. keying through salamander-sim --print-config (stale references)")
    cfg = os.path.join(work, "config")
    refdir = os.path.join(work, "refs")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(cfg, "trials"))
    os.makedirs(os.path.join(cfg, "model"))
    shutil.copy(os.path.join(ROOT, "config", "trials", "walking.yaml"), os.path.join(cfg, "trials"))
    model = os.path.join(cfg, "model", "salamander.yaml")
    shutil.copy(os.path.join(ROOT, "config", "model", "salamander.yaml"), model)
    trial = os.path.join(cfg, "trials", "walking.yaml")
    synthetic_refs(build, cfg, refdir, "walking", [1, 2], guard.SCATTER)
    check(len(os.listdir(os.path.join(refdir, "walking"))) == 6, "one file per (trial, setting, seed): 6 files")
    common = ["--trials", "walking", "--config-dir", cfg, "--references", refdir]
    rc, out = run_guard(["status"] + common, build)
    check(rc == 0 and "done 6 of 6" in out, f"status: 6 valid references, exit 0 (exit {rc})") or show(out)
    original_model, original_trial = open(model).read(), open(trial).read()

    with open(model, "w") as fh:
        fh.write("# a new first comment line\n" + original_model.replace(
            "transition_velocity_m_s: 0.01", "transition_velocity_m_s: 0.01   # an added comment"))
    with open(trial, "w") as fh:
        fh.write(original_trial.replace("trial:", "# edited comment\ntrial:   # here too", 1))
    rc, out = run_guard(["status"] + common, build)
    check(rc == 0 and "done 6 of 6" in out and "STALE" not in out,
          f"comment edits in the model and the trial keep the references valid (exit {rc})") or show(out)

    with open(model, "w") as fh:
        fh.write(original_model.replace("transition_velocity_m_s: 0.01", "transition_velocity_m_s: 0.02"))
    rc, out = run_guard(["status"] + common, build)
    check(rc == 1 and "STALE 1,2 (model changed" in out and "stale 6" in out,
          f"a changed model value makes every reference stale, status exits 1 (exit {rc})") or show(out)
    rc, out = run_guard(["check", "--set", "simulation.integrator=implicit_euler"] + common, build)
    check(rc == 2 and re.search(r"bench/run\.sh guard references --trials walking --settings 1e-5,2e-5,5e-6 "
                                r"--seeds 1,2 --remake", out) is not None and "candidate runs" not in out,
          f"check with stale references: exit 2 naming the remake command, no candidate run (exit {rc})") or show(out)
    rc, out = run_guard(["references", "--dry-run"] + common, build)
    check(rc == 2 and "give --remake" in out, f"references refuses to replace stale ones without --remake (exit {rc})")
    rc, out = run_guard(["references", "--dry-run", "--remake"] + common, build)
    check(rc == 0 and "6 run(s) would be made" in out, f"references --remake --dry-run plans the 6 runs (exit {rc})") \
        or show(out)

    with open(model, "w") as fh:
        fh.write(original_model)
    with open(trial, "w") as fh:
        fh.write(original_trial.replace("frequency_Hz: 2.0", "frequency_Hz: 2.1"))
    rc, out = run_guard(["status"] + common, build)
    check(rc == 1 and "(trial config changed" in out and "model changed" not in out,
          f"a changed trial value makes them stale as 'trial config changed' (exit {rc})") or show(out)
    with open(trial, "w") as fh:
        fh.write(original_trial)
    os.remove(os.path.join(refdir, "walking", "2e-5-seed2.json"))
    rc, out = run_guard(["status"] + common, build)
    check(rc == 1 and "done 5 of 6" in out and re.search(r"ref 2e-5 .* done 1 +missing 2", out) is not None
          and "CPU time left: ~" in out, f"a deleted file is missing again, with the CPU time left (exit {rc})") \
        or show(out)
    rc, out = run_guard(["check"] + common, build)
    check(rc == 2 and re.search(r"bench/run\.sh guard references --trials walking --settings 2e-5 --seeds 2\n", out),
          f"check with a missing reference: exit 2 naming the command that makes it (exit {rc})") or show(out)


# ---------------------------------------------------------------------------------- 3
def metrics(seed=1, status="ok", speed=0.05, duty=(0.70, 0.72, 0.80, 0.78), heading=1.0, com=(0.5, 0.01),
            distance=0.5):
    return {"status": status, "sim_time_s": 10.0 if status == "ok" else 4.2, "distance_m": distance,
            "speed_m_s": speed, "heading_change_deg": heading,
            "duty_factor": None if duty is None else dict(zip(guard.LIMBS, duty)),
            "com_end_m": list(com), "cpu_s": 250.0}


def refs_of(h1=1.0, h2=1.2, h3=0.9, **kw):
    return {"1e-5": metrics(heading=h1, **kw), "2e-5": metrics(heading=h2, **kw), "5e-6": metrics(heading=h3, **kw)}


def test_trajectory_arithmetic():
    print("\n-- 3a. trajectory guard arithmetic (synthetic)")
    R = refs_of()
    g = guard.trajectory_seed(metrics(com=(0.5 + 0.009, 0.01), duty=(0.715, 0.72, 0.80, 0.78), heading=1.9), R)
    check(g["pass"] and abs(g["dcom_pct"] - 1.8) < 1e-9 and abs(g["head_scatter_deg"] - 0.3) < 1e-9
          and g["head_bound_deg"] == 1.0, f"a pass: COM 1.8 %, duty 1.5 pts, heading 0.9 deg under the 1 deg floor")
    g = guard.trajectory_seed(metrics(com=(0.5 + 0.0105, 0.01)), R)
    check(not g["pass"] and not g["checks"]["com"] and abs(g["dcom_pct"] - 2.1) < 1e-9, "COM 2.1 % fails")
    g = guard.trajectory_seed(metrics(duty=(0.70, 0.72, 0.825, 0.78)), R)
    check(not g["pass"] and not g["checks"]["duty"] and g["checks"]["com"], "duty +2.5 points on one limb fails")
    g = guard.trajectory_seed(metrics(heading=2.1), R)
    check(not g["pass"] and not g["checks"]["heading"], "heading 1.1 deg off with a 0.3 deg scatter fails (1 deg floor)")
    g = guard.trajectory_seed(metrics(heading=3.4), refs_of(h1=1.0, h2=3.6, h3=0.9))
    check(g["pass"] and abs(g["head_bound_deg"] - 2.7) < 1e-9, "heading 2.4 deg off passes when the references "
          "scatter 2.7 deg (max - min)")
    g = guard.trajectory_seed(metrics(status="fell"), R)
    check(not g["pass"] and not g["checks"]["status"], "a candidate that stops early fails the seed")
    R2 = refs_of()
    R2["2e-5"]["status"] = "fell"
    g = guard.trajectory_seed(metrics(), R2)
    check(not g["pass"] and any("cannot guard a trajectory" in n for n in g["notes"]),
          "a reference that stopped early fails the seed and says to choose other seeds")
    g = guard.trajectory_seed(metrics(duty=None, heading=float("nan")), refs_of(duty=None))
    check(g["duty"] is None and not g["pass"], "water: no duty compared; a NaN heading fails")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        guard.print_trajectory("walking", 10.0, [1], {1: guard.trajectory_seed(metrics(com=(0.509, 0.01)), R)})
    check("0.009" not in buf.getvalue() and "9.00 mm = 1.80 % of 0.5000 m" in buf.getvalue()
          and "walking: PASS" in buf.getvalue(), "the printed trajectory rows carry the figures")


def test_statistical_arithmetic():
    print("\n-- 3b. statistical guard arithmetic (synthetic)")
    seeds = list(range(1, 9))
    speeds = [0.050, 0.052, 0.048, 0.051, 0.049, 0.050, 0.053, 0.047]
    heads = [5.0, 9.0, 1.0, 7.0, 3.0, 6.0, 4.0, 5.0]
    wob = [0.01, -0.01, 0.02, 0.0, -0.02, 0.01, 0.0, -0.01]   # duty factors vary from seed to seed

    def duty(j, dd=(0, 0, 0, 0)):
        return tuple(b + wob[(j + k) % 8] + dd[k] for k, b in enumerate((0.70, 0.72, 0.80, 0.78)))
    ref = {s: metrics(seed=s, speed=speeds[i], heading=heads[i], duty=duty(i)) for i, s in enumerate(seeds)}

    def cand(dspeed=0.0, dduty=(0, 0, 0, 0), dhead=0.0, sc=1.0, statuses=None):
        out = {}
        for i, s in enumerate(seeds):
            # a different seed order keeps the spread but is no copy
            j = (i + 3) % 8
            out[s] = metrics(seed=s, speed=0.05 + sc * (speeds[j] - 0.05) + dspeed, duty=duty(j, dduty),
                             heading=heads[j] + dhead, status=(statuses or {}).get(s, "ok"))
        return out

    r = guard.statistical_trial(cand(dspeed=0.001, dduty=(0.01, -0.01, 0, 0.005), dhead=0.5), ref, seeds)
    check(r["pass"] and r["two_se_pass"], "a pass: speed +2 %, duty within 1 point, heading +0.5 deg, all within 2 SE")
    # the SE against its formula
    c = cand(dspeed=0.001)
    xs = [c[s]["speed_m_s"] for s in seeds]
    sd = lambda v: math.sqrt(sum((x - sum(v) / len(v)) ** 2 for x in v) / (len(v) - 1))  # noqa: E731
    se = math.sqrt(sd(xs) ** 2 / 8 + sd(speeds) ** 2 / 8)
    r = guard.statistical_trial(c, ref, seeds)
    check(abs(r["quantities"]["speed_m_s"]["se"] - se) < 1e-12, f"two-sample SE = sqrt(s_c^2/8 + s_r^2/8) = {se:.6f}")
    r = guard.statistical_trial(cand(dspeed=0.0026), ref, seeds)
    check(not r["pass"] and not r["quantities"]["speed_m_s"]["gate"], "speed +5.2 % fails the +-5 % bound")
    r = guard.statistical_trial(cand(dspeed=-0.0024), ref, seeds)
    check(r["quantities"]["speed_m_s"]["gate"] and not r["quantities"]["speed_m_s"]["within_2se"] and r["pass"]
          and not r["two_se_pass"], "speed -4.8 %: outside 2 SE (printed) but within the absolute bound: the gate passes")
    r = guard.statistical_trial(cand(dduty=(0, 0, 0.021, 0)), ref, seeds)
    check(not r["pass"] and not r["quantities"]["duty_lh"]["gate"] and r["quantities"]["duty_lf"]["gate"],
          "duty +2.1 points on lh fails")
    hse = r["quantities"]["heading_change_deg"]["se"]
    r = guard.statistical_trial(cand(dhead=2 * hse + 0.05), ref, seeds)
    check(not r["pass"] and not r["quantities"]["heading_change_deg"]["gate"] and 2 * hse > 1.0,
          f"heading outside max(2 SE = {2 * hse:.2f}, 1 deg) fails")
    r = guard.statistical_trial(cand(dhead=2 * hse - 0.05), ref, seeds)
    check(r["pass"], "heading just inside 2 SE passes")
    r = guard.statistical_trial(cand(statuses={3: "fell"}), ref, seeds)
    check(not r["pass"] and 3 in r["status_mismatch"], "a seed that fell in the candidate only fails the trial")
    ref9 = dict(ref)
    ref9[9] = metrics(seed=9, status="fell")
    seeds9 = seeds + [9]
    c9 = cand()
    c9[9] = metrics(seed=9, status="fell", speed=0.01)
    r = guard.statistical_trial(c9, ref9, seeds9)
    check(r["pass"] and r["excluded"] == {9: "fell"} and r["used_seeds"] == seeds,
          "the same early stop in both: left out of both means (8 seeds left: passes)")
    ref8 = dict(ref)
    ref8[8] = metrics(seed=8, status="fell")
    c8 = cand()
    c8[8] = metrics(seed=8, status="fell")
    r = guard.statistical_trial(c8, ref8, seeds)
    check(not r["pass"] and any("fewer than 8" in n for n in r["notes"]), "7 seeds left in the means fail the trial")
    rw = {s: metrics(seed=s, duty=None, speed=speeds[i]) for i, s in enumerate(seeds)}
    cw = {s: metrics(seed=s, duty=None, speed=speeds[(i + 1) % 8]) for i, s in enumerate(seeds)}
    r = guard.statistical_trial(cw, rw, seeds)
    check(list(r["quantities"]) == ["speed_m_s", "heading_change_deg"] and r["pass"], "water: speed and heading only")
    r = guard.statistical_trial(cand(dspeed=0.001), ref, seeds)
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        guard.print_statistical("trotting", 10.0, r, cand(dspeed=0.001), ref)
    out = buf.getvalue()
    q = r["quantities"]["speed_m_s"]
    check(f"{q['se']:.4f}" in out and f"{2 * q['se']:.4f}" in out and "seeds in the means: 1..8" in out
          and out.count("     seed ") == 8 and "GATE PASS" in out,
          "printed: the SE and 2 SE figures, the seeds in the means and a row per seed")


# ---------------------------------------------------------------------------------- 4
def test_errors(build, work):
    print("\n-- 4. error paths")
    empty = os.path.join(work, "empty-refs")
    os.makedirs(empty, exist_ok=True)
    rc, out = run_guard(["check", "--trials", "walking,nope"], build)
    check(rc == 2 and "unknown trial 'nope'" in out, f"an unknown trial: exit 2 ({rc})")
    rc, out = run_guard(["check", "--trials", "swimming", "--references", empty,
                         "--set", "simulation.integrator=implicit_euler"], build)
    check(rc == 2 and "bench/run.sh guard references --trials swimming --settings 1e-5,2e-5,5e-6 --seeds 1,2" in out
          and "no verdict" in out, f"missing references: exit 2 naming the command ({rc})") or show(out)
    rc, out = run_guard(["check", "--trials", "trotting", "--references", empty,
                         "--set", "simulation.integrator=bogus_stepper"], build)
    check(rc == 2 and "refused" in out and "bogus_stepper" in out and "== references" not in out,
          f"a candidate --set the simulator refuses: exit 2 before anything else ({rc})") or show(out)
    rc, out = run_guard(["check", "--trials", "walking", "--references", empty, "--set",
                         "simulation.integrator=implicit_euler", "--set", "simulation.accuracy=1e-3"], build)
    check(rc == 2 and "refused" in out, f"a key of another integrator is refused: exit 2 ({rc})")
    rc, out = run_guard(["check", "--quick"], build)
    check(rc == 2 and "never run on --quick" in out, f"--quick: exit 2 ({rc})")
    rc, out = run_guard(["check", "--trials", "trotting", "--seeds", "1..4", "--references", empty], build)
    check(rc == 2 and "at least 8 seeds" in out, f"fewer than 8 statistical seeds: exit 2 ({rc})")
    rc, out = run_guard(["check", "--duration", "0.3", "--references", os.path.join(ROOT, "bench", "references")],
                        build)
    check(rc == 2 and "may not write" in out, f"a self-test into bench/references: exit 2 ({rc})")


# ---------------------------------------------------------------------------------- 5
def listing(d):
    out = []
    for base, _, files in os.walk(d):
        out += [os.path.relpath(os.path.join(base, f), d) for f in files]
    return sorted(out)


def test_self_test(build):
    print("\n-- 5. a real self-test run (--duration 0.3)")
    store = os.path.join(build, "guard-selftest", "references")
    shutil.rmtree(store, ignore_errors=True)
    committed = listing(os.path.join(ROOT, "bench", "references"))
    args = ["check", "--duration", "0.3", "--trials", "walking,walking-turn-bend", "--trajectory-seeds", "1",
            "--statistical-seeds", "1", "--set", "simulation.integrator=implicit_euler"]
    t0 = time.time()
    rc, out = run_guard(args, build, via_run_sh=True)
    print(f"      ({time.time() - t0:.0f} s)")
    check(rc in (0, 1), f"the self-test ran to a result (exit {rc})") or show(out, 60)
    check("WARNING" not in out, "an integrator --set changes nothing but the simulation: section (no warning)")
    check("NOT A GUARD VERDICT" in out and "self-test result:" in out and "verdict: PASS" not in out
          and "verdict: FAIL" not in out, "it says it is NOT a guard verdict, and gives none")
    made = listing(store)
    check(made == ["walking-turn-bend/1e-5-seed1.json", "walking/1e-5-seed1.json", "walking/2e-5-seed1.json",
                   "walking/5e-6-seed1.json"], f"its references are under the build tree: {made}")
    check(listing(os.path.join(ROOT, "bench", "references")) == committed, "bench/references/ is untouched")
    check(re.search(r"\[4/4\] ref walking-turn-bend 1e-5 seed 1 0\.3 s: ok, .* ETA \d\d:\d\d", out) is not None,
          "progress per finished reference with an ETA")
    check(re.search(r"COM end \([-+0-9.]+, [-+0-9.]+\) m vs .* % of 0\.0\d+ m", out) is not None,
          "the trajectory guard read the COM from the logs")
    check(re.search(r"speed m/s +0\.0\d+ +0\.0\d+", out) is not None, "the statistical table has the speed means")
    with open(os.path.join(store, "walking", "1e-5-seed1.json")) as fh:
        e = json.load(fh)
    check(e["key"]["duration_s"] == 0.3 and e["metrics"]["status"] == "ok" and e["metrics"]["com_end_m"]
          and "simulation.integrator=semi_explicit_euler2" in e["key"]["sets"] and ROOT not in json.dumps(e)
          and build not in json.dumps(e),
          "a stored reference: the old integrator named, duration 0.3, COM end, no machine path")
    rc2, out2 = run_guard(args, build)
    check(rc2 == rc and "running" not in out2 and "4 reference run(s) stored, every key matches" in out2,
          "a second run reuses the stored references")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--only", default=None)
    a = ap.parse_args()
    build = os.path.abspath(a.build_dir)
    work = os.path.join(build, "tests", "bench_guard_work")
    only = a.only.split(",") if a.only else ["hashing", "keying", "arithmetic", "errors", "selftest"]
    t0 = time.time()
    if "hashing" in only:
        test_hashing()
    if "arithmetic" in only:
        test_trajectory_arithmetic()
        test_statistical_arithmetic()
    if "keying" in only:
        test_keying(build, work)
    if "errors" in only:
        test_errors(build, work)
    if "selftest" in only:
        test_self_test(build)
    print(f"\n{len(FAILS)} failure(s) in {time.time() - t0:.0f} s" + (": " + "; ".join(FAILS) if FAILS else ""))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
