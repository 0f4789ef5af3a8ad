#!/usr/bin/env python3
"""The implicit stepper's two accuracy guards (issue 12 item 3; docs/performance.md, "Accuracy
guards of the implicit stepper"). Run it as `bench/run.sh guard MODE ...`.

Modes:
  check       guard a candidate (--set KEY=VALUE ..., as for salamander-sim) against the stored
              references: the trajectory guard on walking and swimming (seeds 1,2), the
              statistical guard on trotting, cpg-walking, cpg-swimming and the six turning trials
              (seeds 1..8). Exit 0 every trial passes, 1 one fails, 2 bad input
  calibrate   the guards with the accuracy 5e-6 reference as the candidate against the 1e-5 one
              (both stored): it must pass, or the guard is too tight for its own references
  references  run the missing reference trials (the old adaptive integrator, named explicitly)
              one at a time and store each (trial, accuracy, seed) result as soon as it ends, in
              bench/references/<trial>/<accuracy>-seed<N>.json; resumable (stored, valid results
              are skipped) and splittable (--trials, --seeds, --settings)
  status      what is stored, valid, stale or missing, and the CPU time left (runs nothing)

A reference is keyed by the resolved model text, the resolved trial config (plugin defaults
included), the reference's --set list and the duration (never by the binaries: a stepper
rebuild re-runs no reference). `check` and `calibrate` never run a reference by themselves: a
missing or stale one is an error (exit 2) that names the command making it (--remake makes
them first, hours of CPU for the full set).

Always full-length trials: the trial file's duration (10 s walking, trotting, swimming and the
cpg trials, 5 s the turning ones). There is no --quick. --duration S is a self-test of the tool
only: it prints that the result is NOT a guard verdict, keeps its references apart
(<build>/guard-selftest/references) and makes missing ones itself.

Exit codes: 0 pass (status: every reference stored and valid); 1 a guarded trial fails (status:
something missing or stale); 2 bad input (unknown trial, missing or stale reference, a candidate
--set the simulator refuses, no simulator); 130 interrupted (stored results are kept).
"""
import argparse
import hashlib
import json
import math
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from bench import default_build_dir, git_line, machine_line, say, sha256_files  # noqa: E402

FORMAT = "salamander-guard-reference 2"
LIMBS = ("lf", "rf", "lh", "rh")
COMMAND = "bench/run.sh guard"   # how the remake commands are spelled (from the source tree's root)

# The reference: the old adaptive integrator (the default physics before any switch), named
# explicitly, at tighter accuracies; v_t and every other model value are the model file's. The
# primary is 1e-5; the three make the trajectory guard's heading scatter; 5e-6 is the
# calibration's candidate.
REF_INTEGRATOR = "semi_explicit_euler2"
REFERENCES = {
    "1e-5": [f"simulation.integrator={REF_INTEGRATOR}", "simulation.accuracy=1e-5"],
    "2e-5": [f"simulation.integrator={REF_INTEGRATOR}", "simulation.accuracy=2e-5"],
    "5e-6": [f"simulation.integrator={REF_INTEGRATOR}", "simulation.accuracy=5e-6"],
}
PRIMARY = "1e-5"
SCATTER = ("1e-5", "2e-5", "5e-6")
CALIBRATION = "5e-6"

# trial -> (guard, minimum duration in s). The duration is the trial file's duration_s, and at
# least the issue's minimum (10 s walking and trotting, 5 s swimming).
TRIALS = {
    "walking": ("trajectory", 10.0),
    "swimming": ("trajectory", 5.0),
    "trotting": ("statistical", 10.0),
    "cpg-walking": ("statistical", 0.0),
    "cpg-swimming": ("statistical", 0.0),
    "walking-turn-bend": ("statistical", 0.0),
    "walking-turn-sidestep": ("statistical", 0.0),
    "walking-turn-both": ("statistical", 0.0),
    "trotting-turn-bend": ("statistical", 0.0),
    "trotting-turn-sidestep": ("statistical", 0.0),
    "trotting-turn-both": ("statistical", 0.0),
}
TRAJECTORY_TRIALS = [t for t, (g, _) in TRIALS.items() if g == "trajectory"]
STATISTICAL_TRIALS = [t for t, (g, _) in TRIALS.items() if g == "statistical"]
TRAJECTORY_SEEDS = [1, 2]
STATISTICAL_SEEDS = list(range(1, 9))
MIN_TRAJECTORY_SEEDS = 2
MIN_STATISTICAL_SEEDS = 8

# Bounds (inclusive).
COM_PCT = 2.0          # trajectory: |COM end - primary's| <= 2 % of the primary's distance
DUTY_PTS = 2.0         # both guards: duty factor within 2 points per limb
HEAD_FLOOR_DEG = 1.0   # trajectory: max(reference scatter, 1 deg); statistical heading: max(2 SE, 1 deg)
SPEED_PCT = 5.0        # statistical: speed mean within 5 % of the reference mean
SE_FACTOR = 2.0        # statistical: the 2-SE test (printed for every quantity; heading's gate)

# CPU seconds per simulated second of a reference run, before any is stored (measured on the
# shared 2-core machine, 2026-12-22, with other work running: walking 1 s at 1e-5 26 s of CPU,
# 0.3 s at 2e-5 / 5e-6 14 / 30 s per s, trotting 35, swimming 0.5 s at 1e-5 67). Stored runs
# replace these: a trial's own measured rate, else its environment's.
PRIOR_RATES = {"ground": {"1e-5": 28.0, "2e-5": 16.0, "5e-6": 36.0},
               "water": {"1e-5": 67.0, "2e-5": 47.0, "5e-6": 95.0}}

COMMITTED_REFS = os.path.join(HERE, "references")


class GuardInputError(Exception):
    """Bad input (exit 2): the message names what is wrong and, where there is one, the fix."""


# ------------------------------------------------------------------------ hashing the inputs
def strip_yaml_comment(line):
    """The line without its YAML comment: a '#' at the start or after a blank, outside quotes."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


def normalise_yaml(text):
    """Comments, blank lines and trailing blanks removed: an edited comment keeps the hash."""
    out = []
    for line in text.splitlines():
        line = strip_yaml_comment(line).rstrip()
        if line.strip():
            out.append(line)
    return "\n".join(out) + "\n"


def split_print_config(text):
    """(trial text, controller name, plugin parameter lines, model text) of `salamander-sim
    --print-config`: the resolved trial YAML, the plugin's parameters with their defaults (comment
    lines) and the model file's text (comment lines, '#   ' prefixed). Paths are dropped."""
    trial, plugin, model = [], [], []
    controller = None
    state = "trial"
    for line in text.splitlines():
        m = re.match(r"^# controller '([^']*)' from .*parameters with defaults:\s*$", line)
        if m:
            controller, state = m.group(1), "plugin"
            continue
        if line.startswith("# model:"):
            state = "model"
            continue
        if line.startswith("# trial:"):
            continue
        if state == "trial":
            trial.append(line)
        elif state == "plugin":
            if line.startswith("#   "):
                plugin.append(line[4:])
            else:
                trial.append(line)
        else:
            if line.startswith("#   "):
                model.append(line[4:])
            elif line.rstrip() in ("#", "#  ", "# "):
                model.append("")
            else:
                trial.append(line)
    if state != "model" or not model:
        raise GuardInputError("salamander-sim --print-config printed no model block ('# model: PATH' followed by "
                              "the model text): the guard cannot key its references")
    return "\n".join(trial), controller, "\n".join(plugin), "\n".join(model)


def input_hashes(print_config_text):
    """(model_sha256, trial_sha256) of a --print-config output. The model hash is of the model file's
    text as the simulator printed it (a model has no defaults and no overrides: the file is the
    resolved model), comments and blank lines removed; the trial hash is of the resolved trial YAML
    and the controller's parameters with their defaults."""
    trial, controller, plugin, model = split_print_config(print_config_text)
    m = hashlib.sha256(normalise_yaml(model).encode()).hexdigest()
    t = hashlib.sha256((normalise_yaml(trial) + f"--- controller {controller}\n" + normalise_yaml(plugin))
                       .encode()).hexdigest()
    return m, t


def without_simulation(print_config_text):
    """The resolved trial text without its simulation: section (flow or block style): what a
    candidate and its reference must share."""
    trial, controller, plugin, _ = split_print_config(print_config_text)
    out, skip = [], False
    for line in normalise_yaml(trial).splitlines():
        if re.match(r"^simulation:", line):
            skip = True
            continue
        if skip and line.startswith((" ", "\t")):
            continue
        skip = False
        out.append(line)
    return "\n".join(out) + f"\n--- controller {controller}\n" + normalise_yaml(plugin)


def reference_key(model_sha256, trial_sha256, sets, duration_s):
    return {"model_sha256": model_sha256, "trial_sha256": trial_sha256, "sets": list(sets),
            "duration_s": float(duration_s)}


def key_differences(stored, current):
    """What differs between a stored reference's key and the current one (empty: valid)."""
    names = {"model_sha256": "model", "trial_sha256": "trial config", "sets": "--set list",
             "duration_s": "duration"}
    out = []
    for k, what in names.items():
        a, b = (stored or {}).get(k), current.get(k)
        if a != b:
            if k.endswith("sha256"):
                out.append(f"{what} changed (stored {str(a)[:12]}, now {str(b)[:12]})")
            else:
                out.append(f"{what} changed (stored {a}, now {b})")
    return out


# ------------------------------------------------------------------- the reference store
# One file per (trial, reference setting, seed): written temp-then-rename as soon as its run ends,
# so an interrupted batch loses at most the run in progress, and sessions that make disjoint parts
# never write the same file (their commits merge without conflicts).
def seeds_text(seeds):
    seeds = sorted(seeds)
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}"
    return ",".join(str(s) for s in seeds)


def ref_path(refdir, trial, setting, seed):
    return os.path.join(refdir, trial, f"{setting}-seed{seed}.json")


def remake_command(trials, settings=None, seeds=None, remake=False):
    cmd = f"{COMMAND} references --trials {','.join(trials)}"
    if settings:
        cmd += f" --settings {','.join(settings)}"
    if seeds:
        cmd += f" --seeds {seeds_text(seeds)}"
    return cmd + (" --remake" if remake else "")


def read_ref(refdir, trial, setting, seed, key):
    """('valid', metrics, []) | ('missing', None, [why]) | ('stale', metrics, [reasons])."""
    p = ref_path(refdir, trial, setting, seed)
    if not os.path.exists(p):
        return "missing", None, []
    try:
        with open(p) as fh:
            e = json.load(fh)
    except (OSError, ValueError) as err:
        return "missing", None, [f"unreadable ({err}): made again"]
    if not isinstance(e, dict) or e.get("format") != FORMAT or e.get("trial") != trial \
            or e.get("setting") != setting or e.get("seed") != seed or not isinstance(e.get("metrics"), dict):
        return "stale", None, [f"not a {FORMAT!r} file of {trial} {setting} seed {seed}"]
    diff = key_differences(e.get("key"), key)
    if diff:
        return "stale", e["metrics"], diff
    return "valid", e["metrics"], []


def scrub(text):
    """No machine paths in stored data: an absolute path keeps its last component."""
    return re.sub(r"(?<![\w.])/(?:[^\s/:'\"]+/)+([^\s/:'\"]+)", r"\1", text or "")


def write_ref(refdir, trial, setting, seed, key, metrics, made, remake_extra=""):
    p = ref_path(refdir, trial, setting, seed)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    e = {"format": FORMAT, "trial": trial, "setting": setting, "seed": seed,
         "what": (f"summary metrics of config/trials/{trial}.yaml run with {' '.join('--set ' + s for s in key['sets'])} "
                  f"--seed {seed} --duration {key['duration_s']:g}: a reference of bench/guard.py (docs/performance.md, "
                  "'Accuracy guards of the implicit stepper'); keyed by the resolved model and trial texts, the --set "
                  "list and the duration, not by the binaries"),
         "key": key, "metrics": metrics, "made": made,
         "remake": remake_command([trial], [setting], [seed], remake=True) + remake_extra}
    tmp = f"{p}.tmp{os.getpid()}"
    with open(tmp, "w") as fh:
        json.dump(sanitize(e), fh, indent=1)
        fh.write("\n")
    os.replace(tmp, p)
    return p


# ------------------------------------------------------------------------ guard arithmetic
def finite(x):
    return x is not None and isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def trajectory_seed(cand, refs):
    """The trajectory guard on one seed: the candidate against the primary reference.

    cand, refs[setting]: metrics (status, sim_time_s, distance_m, heading_change_deg, duty_factor
    {limb: fraction} or None, com_end_m [x, y]); refs holds every SCATTER setting of this seed.
    Early stops: the seed passes only when the candidate and every reference ended 'ok' (a
    trajectory that stopped is not comparable point by point). Returns every figure and 'pass'."""
    p = refs[PRIMARY]
    g = {"status": cand.get("status"), "ref_status": p.get("status"), "notes": [], "checks": {}}
    stopped = {s: r.get("status") for s, r in refs.items() if r.get("status") != "ok"}
    if stopped:
        g["checks"]["status"] = False
        g["notes"].append("reference(s) stopped early on this seed (" + ", ".join(
            f"{s} {st} at {refs[s].get('sim_time_s')} s" for s, st in stopped.items()) + "): this seed cannot guard a "
            "trajectory; choose other --trajectory-seeds (and make their references)")
    if cand.get("status") != "ok":
        g["checks"]["status"] = False
        g["notes"].append(f"the candidate stopped early: {cand.get('status')} at {cand.get('sim_time_s')} s")
    # COM end point against the primary's distance travelled
    dist = p.get("distance_m")
    g["distance_m"] = dist
    g["com_end_m"], g["ref_com_end_m"] = cand.get("com_end_m"), p.get("com_end_m")
    if g["com_end_m"] and g["ref_com_end_m"] and finite(dist) and dist > 0:
        d = math.hypot(g["com_end_m"][0] - g["ref_com_end_m"][0], g["com_end_m"][1] - g["ref_com_end_m"][1])
        g["dcom_m"] = d
        g["dcom_pct"] = 100.0 * d / dist
        g["checks"]["com"] = g["dcom_pct"] <= COM_PCT
    else:
        g["dcom_m"] = g["dcom_pct"] = None
        g["notes"].append("no COM end point or no distance: COM not compared")
        g["checks"]["com"] = False
    # duty factors per limb, in points (ground only)
    cd, rd = cand.get("duty_factor"), p.get("duty_factor")
    if cd is None and rd is None:
        g["duty"] = None
    else:
        g["duty"] = {}
        ok = True
        for k in LIMBS:
            a = (cd or {}).get(k)
            b = (rd or {}).get(k)
            dd = 100.0 * (a - b) if finite(a) and finite(b) else None
            g["duty"][k] = {"cand_pts": 100.0 * a if finite(a) else None,
                            "ref_pts": 100.0 * b if finite(b) else None, "diff_pts": dd}
            ok = ok and dd is not None and abs(dd) <= DUTY_PTS
        g["checks"]["duty"] = ok
    # heading against the primary's; bound max(max - min over the references, 1 deg)
    hs = {s: refs[s].get("heading_change_deg") for s in SCATTER if s in refs}
    g["ref_headings_deg"] = hs
    hc, hp = cand.get("heading_change_deg"), p.get("heading_change_deg")
    g["heading_deg"], g["ref_heading_deg"] = hc, hp
    if finite(hc) and finite(hp) and len(hs) == len(SCATTER) and all(finite(h) for h in hs.values()):
        g["head_scatter_deg"] = max(hs.values()) - min(hs.values())
        g["head_bound_deg"] = max(g["head_scatter_deg"], HEAD_FLOOR_DEG)
        g["dhead_deg"] = hc - hp
        g["checks"]["heading"] = abs(g["dhead_deg"]) <= g["head_bound_deg"]
    else:
        g["head_scatter_deg"] = g["head_bound_deg"] = g["dhead_deg"] = None
        g["notes"].append("a heading is missing (NaN, or a reference setting not given): heading not compared")
        g["checks"]["heading"] = False
    g["pass"] = all(g["checks"].values())
    return g


def mean_sd(xs):
    n = len(xs)
    m = statistics.fmean(xs) if n else float("nan")
    sd = statistics.stdev(xs) if n >= 2 else float("nan")
    return n, m, sd


def two_sample_se(a, b):
    """The standard error of the difference of two seed means, sqrt(s_a^2/n_a + s_b^2/n_b), with
    the sample standard deviations (n - 1). The seeds are treated as two independent samples:
    the same seed number in both runs is no pairing once a trial is chaotic. NaN below 2 values."""
    na, _, sa = mean_sd(a)
    nb, _, sb = mean_sd(b)
    if na < 2 or nb < 2:
        return float("nan")
    return math.sqrt(sa * sa / na + sb * sb / nb)


def quantities(metrics_list):
    """The statistical guard's quantities: speed, duty per limb (when any run has duty factors:
    not in water), heading change."""
    q = ["speed_m_s"]
    if any(m.get("duty_factor") for m in metrics_list):
        q += [f"duty_{k}" for k in LIMBS]
    return q + ["heading_change_deg"]


def value(m, q):
    if q.startswith("duty_"):
        v = (m.get("duty_factor") or {}).get(q[5:])
        return 100.0 * v if finite(v) else None   # points
    v = m.get(q)
    return v if finite(v) else None


def statistical_trial(cand, ref, seeds, min_seeds=MIN_STATISTICAL_SEEDS):
    """The statistical guard on one trial. cand, ref: {seed: metrics}.

    For each quantity: the candidate's and the reference's seed means, their difference, the
    two-sample SE and whether |diff| <= 2 SE (printed for every quantity), and the gate: speed
    within 5 % of the reference mean, duty within 2 points per limb, heading within max(2 SE, 1 deg)
    (the issue gives heading no absolute bound).

    Early stops: a seed with the same non-ok status in both runs is left out of both means (and
    reported); a seed whose statuses differ fails the trial; fewer than min_seeds seeds left in
    the means fails it too. A quantity missing (NaN) in both runs of a seed leaves that seed out of
    that quantity; missing in one run only fails the trial."""
    r = {"seeds": list(seeds), "excluded": {}, "status_mismatch": {}, "notes": [], "quantities": {}}
    used = []
    for s in seeds:
        a, b = cand[s].get("status"), ref[s].get("status")
        if a != b:
            r["status_mismatch"][s] = {"candidate": a, "reference": b}
        elif a != "ok":
            r["excluded"][s] = a
        else:
            used.append(s)
    r["used_seeds"] = used
    ok = not r["status_mismatch"]
    if r["status_mismatch"]:
        r["notes"].append("statuses differ on seed(s) " + ", ".join(
            f"{s} (candidate {v['candidate']}, reference {v['reference']})" for s, v in r["status_mismatch"].items())
            + ": FAIL")
    if len(used) < min_seeds:
        ok = False
        r["notes"].append(f"{len(used)} seed(s) in the means, fewer than {min_seeds}: FAIL (give more seeds, e.g. "
                          f"--statistical-seeds 1..{max(seeds) + min_seeds - len(used)}, and make their references)")
    two_se_all = True
    for q in quantities([cand[s] for s in used] + [ref[s] for s in used]):
        xs, ys, left, one_sided = [], [], [], []
        for s in used:
            x, y = value(cand[s], q), value(ref[s], q)
            if x is None and y is None:
                left.append(s)
            elif x is None or y is None:
                one_sided.append(s)
            else:
                xs.append(x)
                ys.append(y)
        n, ma, sa = mean_sd(xs)
        _, mb, sb = mean_sd(ys)
        se = two_sample_se(xs, ys)
        diff = ma - mb if n else float("nan")
        if q == "speed_m_s":
            bound, bound_text = SPEED_PCT / 100.0 * abs(mb), f"{SPEED_PCT:g} % of the reference mean"
        elif q.startswith("duty_"):
            bound, bound_text = DUTY_PTS, f"{DUTY_PTS:g} points"
        else:
            bound = max(SE_FACTOR * se, HEAD_FLOOR_DEG) if math.isfinite(se) else float("nan")
            bound_text = f"max({SE_FACTOR:g} SE, {HEAD_FLOOR_DEG:g} deg)"
        within_2se = bool(math.isfinite(se) and math.isfinite(diff) and abs(diff) <= SE_FACTOR * se)
        gate = bool(n >= 2 and not one_sided and math.isfinite(bound) and math.isfinite(diff) and abs(diff) <= bound)
        r["quantities"][q] = {"n": n, "cand_mean": ma, "ref_mean": mb, "cand_sd": sa, "ref_sd": sb, "diff": diff,
                              "se": se, "two_se": SE_FACTOR * se, "within_2se": within_2se, "bound": bound,
                              "bound_text": bound_text, "gate": gate, "left_out_seeds": left,
                              "one_sided_seeds": one_sided}
        if one_sided:
            r["notes"].append(f"{q}: missing (NaN) in one run only on seed(s) {seeds_text(one_sided)}: FAIL")
        if left:
            r["notes"].append(f"{q}: NaN in both runs of seed(s) {seeds_text(left)}: left out of this quantity")
        if n < 2:
            r["notes"].append(f"{q}: {n} seed(s) with values, an SE needs 2: FAIL")
        ok = ok and gate
        two_se_all = two_se_all and within_2se
    r["pass"] = ok
    r["two_se_pass"] = two_se_all and not r["status_mismatch"]
    return r


# ---------------------------------------------------------------------------- printing
def fmt(x, f):
    return f.format(x) if finite(x) else "n/a"


def print_trajectory(trial, duration, seeds, per):
    say(f"\n== trajectory guard: {trial}, {duration:g} s, seeds {seeds_text(seeds)}; the candidate vs the primary "
        f"reference (accuracy {PRIMARY}) per seed")
    say(f"   bounds: COM end <= {COM_PCT:g} % of the reference's distance; duty <= {DUTY_PTS:g} points per limb; "
        f"|heading - reference's| <= max(scatter of the references {', '.join(SCATTER)}, {HEAD_FLOOR_DEG:g} deg); "
        "every run 'ok' to the end")
    def pf(ok):
        return "PASS" if ok else "FAIL"
    for seed in seeds:
        g = per[seed]
        say(f"   seed {seed}: status {g['status']} (reference {g['ref_status']})"
            + ("" if g["checks"].get("status", True) else "  FAIL"))
        if g["dcom_pct"] is not None:
            ce, re_ = g["com_end_m"], g["ref_com_end_m"]
            say(f"     COM end ({ce[0]:+.4f}, {ce[1]:+.4f}) m vs ({re_[0]:+.4f}, {re_[1]:+.4f}) m: "
                f"{g['dcom_m'] * 1e3:.2f} mm = {g['dcom_pct']:.2f} % of {g['distance_m']:.4f} m "
                f"(<= {COM_PCT:g} %)  {pf(g['checks']['com'])}")
        else:
            say("     COM end: not compared  FAIL")
        if g["duty"] is not None:
            parts = [f"{k} {fmt(g['duty'][k]['cand_pts'], '{:.1f}')}/{fmt(g['duty'][k]['ref_pts'], '{:.1f}')} "
                     f"({fmt(g['duty'][k]['diff_pts'], '{:+.2f}')})" for k in LIMBS]
            say(f"     duty pts cand/ref (diff): {'; '.join(parts)} (<= {DUTY_PTS:g})  {pf(g['checks']['duty'])}")
        else:
            say("     duty: none (water)")
        hs = ", ".join(f"{s} {fmt(h, '{:+.3f}')}" for s, h in g["ref_headings_deg"].items())
        say(f"     heading {fmt(g['heading_deg'], '{:+.3f}')} deg vs {fmt(g['ref_heading_deg'], '{:+.3f}')}: "
            f"{fmt(g['dhead_deg'], '{:+.3f}')} deg (<= max(scatter {fmt(g['head_scatter_deg'], '{:.3f}')}, "
            f"{HEAD_FLOOR_DEG:g}) = {fmt(g['head_bound_deg'], '{:.3f}')}; references {hs})  "
            f"{pf(g['checks']['heading'])}")
        for n in g["notes"]:
            say(f"     note: {n}")
        say(f"     seed {seed}: {pf(g['pass'])}")
    ok = all(per[s]["pass"] for s in seeds)
    say(f"   {trial}: {'PASS' if ok else 'FAIL'} (" + ", ".join(
        f"seed {s} {'PASS' if per[s]['pass'] else 'FAIL'}" for s in seeds) + ")")
    return ok


def print_statistical(trial, duration, r, cand, ref, cand_label="candidate", ref_label=f"reference {PRIMARY}"):
    seeds = r["seeds"]
    say(f"\n== statistical guard: {trial}, {duration:g} s, seeds {seeds_text(seeds)}; seed means of the {cand_label} "
        f"vs the {ref_label}")
    exc = ", ".join(f"{s} ({st} in both)" for s, st in r["excluded"].items()) or "none"
    say(f"   seeds in the means: {seeds_text(r['used_seeds']) if r['used_seeds'] else 'none'}; "
        f"left out (the same early stop in both): {exc}")
    say("   SE = sqrt(s_c^2/n_c + s_r^2/n_r) (two-sample, sample SDs); the 2-SE test is printed, the gate is the "
        "absolute bound")
    say(f"   {'quantity':20s} {'cand mean':>10s} {'ref mean':>10s} {'diff':>9s} {'SE':>8s} {'2 SE':>8s} "
        f"{'|d|<=2SE':>8s} {'gate bound':>10s}  GATE")
    for q, v in r["quantities"].items():
        label = {"speed_m_s": "speed m/s", "heading_change_deg": "heading change deg"}.get(
            q, q.replace("duty_", "duty ") + " pts")
        f = "{:.4f}" if q == "speed_m_s" else "{:.2f}"
        say(f"   {label:20s} {fmt(v['cand_mean'], f):>10s} {fmt(v['ref_mean'], f):>10s} "
            f"{fmt(v['diff'], '{:+' + f[2:]):>9s} {fmt(v['se'], f):>8s} {fmt(v['two_se'], f):>8s} "
            f"{'yes' if v['within_2se'] else 'no':>8s} {fmt(v['bound'], f):>10s}  {'PASS' if v['gate'] else 'FAIL'}"
            f"   (n {v['n']}; sd {fmt(v['cand_sd'], f)} / {fmt(v['ref_sd'], f)}; bound {v['bound_text']})")
    for s in seeds:
        c, b = cand[s], ref[s]
        dl = lambda m: "/".join(fmt(value(m, "duty_" + k), "{:.0f}") for k in LIMBS) if m.get("duty_factor") else "-"  # noqa: E731
        say(f"     seed {s}: status {c.get('status')}/{b.get('status')}  speed {fmt(c.get('speed_m_s'), '{:.4f}')}/"
            f"{fmt(b.get('speed_m_s'), '{:.4f}')}  heading {fmt(c.get('heading_change_deg'), '{:+.2f}')}/"
            f"{fmt(b.get('heading_change_deg'), '{:+.2f}')}  duty {dl(c)} / {dl(b)}   (candidate/reference)")
    for n in r["notes"]:
        say(f"   note: {n}")
    say(f"   {trial}: GATE {'PASS' if r['pass'] else 'FAIL'}; 2-SE test (not the gate): "
        f"{'every quantity within 2 SE' if r['two_se_pass'] else 'some quantity outside 2 SE'}")
    return r["pass"]


def fmt_cpu(s):
    if s < 120:
        return f"{s:.0f} s"
    if s < 7200:
        return f"{s / 60:.0f} min"
    return f"{s / 3600:.1f} h"


# --------------------------------------------------------------------------- the simulator
class Simulator:
    def __init__(self, build, work, config_dir, timeout=None):
        self.build = build
        self.sim = os.path.join(build, "tools", "salamander-sim")
        self.work = work
        self.config_dir = config_dir
        self.timeout = timeout
        self.inputs = os.path.join(work, "inputs")
        self.model = None
        self._pylog = None
        self.pylog_error = None
        self.bin_hash = None

    def check(self):
        if not os.access(self.sim, os.X_OK):
            raise GuardInputError(f"salamander-sim not found: {self.sim} (build the targets salamander-sim "
                                  f"salamander_plugins salamander_lcmtypes_python, or give --build-dir)")

    def binaries(self):
        import glob
        return ([self.sim] + sorted(glob.glob(os.path.join(self.build, "libsalamander", "libsalamander.so*")))
                + sorted(glob.glob(os.path.join(self.build, "plugins-out", "*.so"))))

    def snapshot(self, trials):
        """Copies the trial files and the model into the work directory: every run and every key of
        this invocation reads the same inputs while someone edits config/."""
        os.makedirs(os.path.join(self.inputs, "trials"), exist_ok=True)
        for t in trials:
            src = os.path.join(self.config_dir, "trials", t + ".yaml")
            if not os.path.exists(src):
                raise GuardInputError(f"trial file missing: {src}")
            shutil.copy(src, os.path.join(self.inputs, "trials", t + ".yaml"))
        src = os.path.join(self.config_dir, "model", "salamander.yaml")
        if not os.path.exists(src):
            raise GuardInputError(f"model file missing: {src}")
        self.model = os.path.join(self.inputs, "salamander.yaml")
        shutil.copy(src, self.model)
        self.bin_hash = sha256_files(self.binaries())

    def binaries_changed(self):
        h = sha256_files(self.binaries())
        changed = h != self.bin_hash
        self.bin_hash = h
        return changed

    def base(self, trial):
        return [self.sim, "--config", os.path.join(self.inputs, "trials", trial + ".yaml"), "--model", self.model]

    def print_config(self, trial, sets=(), seed=None, duration=None):
        cmd = self.base(trial) + ["--print-config"]
        if seed is not None:
            cmd += ["--seed", str(seed)]
        if duration is not None:
            cmd += ["--duration", f"{duration:g}"]
        for s in sets:
            cmd += ["--set", s]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            raise GuardInputError(f"{trial} with {' '.join('--set ' + s for s in sets) or 'no --set'}: salamander-sim "
                                  f"refused it (exit {p.returncode}): "
                                  f"{p.stderr.strip() or 'salamander-sim --print-config failed'}")
        return p.stdout

    def trial_facts(self, trial):
        """(duration, environment) of the trial file as resolved."""
        text = self.print_config(trial)
        m = re.search(r"^  duration_s:\s*([-+0-9.eE]+)", text, re.M)
        e = re.search(r"^  environment:\s*(\w+)", text, re.M)
        if not m:
            raise GuardInputError(f"{trial}: no trial.duration_s in --print-config")
        return max(float(m.group(1)), TRIALS[trial][1]), (e.group(1) if e else "ground")

    def key(self, trial, sets, duration):
        # the seed is a level of the store of its own: the text is resolved with a fixed --seed 0
        text = self.print_config(trial, sets, seed=0, duration=duration)
        m, t = input_hashes(text)
        return reference_key(m, t, sets, duration), without_simulation(text)

    def pylog(self):
        if self._pylog is None:
            self._pylog = False
            d = os.path.join(self.build, "lcmtypes", "python")
            if not os.path.isdir(os.path.join(d, "salamander")):
                self.pylog_error = f"no salamander Python package in {d} (target salamander_lcmtypes_python)"
            else:
                sys.path.insert(0, d)
                try:
                    import salamander.log
                    self._pylog = salamander.log
                except Exception as e:  # numpy missing, stale package ...
                    self.pylog_error = f"{d}: {e}"
                    sys.path.pop(0)
        return self._pylog

    def run(self, trial, sets, seed, duration, com):
        """One trial; its metrics (from --summary-json; the COM from the log when com), or a metrics
        dict whose status says why there is none (timed_out, no_summary_exit_N)."""
        summary = os.path.join(self.work, "summary.json")
        log = os.path.join(self.work, "run.lcmlog")
        for f in (summary, log):
            if os.path.exists(f):
                os.remove(f)
        cmd = self.base(trial) + ["--seed", str(seed), "--duration", f"{duration:g}", "--quiet",
                                  "--summary-json", summary]
        for s in sets:
            cmd += ["--set", s]
        if com:
            cmd += ["--log", log]
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=self.timeout)
            rc, err = p.returncode, p.stderr.strip()
        except subprocess.TimeoutExpired:
            rc, err = None, f"killed after --trial-timeout {self.timeout:g} s"
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        if rc == 1:
            raise GuardInputError(f"{trial} seed {seed}: salamander-sim refused the input: {err}")
        if rc in (130, 143, -2, -15):
            raise KeyboardInterrupt
        try:
            with open(summary) as fh:
                j = json.load(fh)
        except (OSError, ValueError):
            j = None
        m = {"status": j.get("status", "?") if j else ("timed_out" if rc is None else f"no_summary_exit_{rc}"),
             "sim_time_s": None, "distance_m": None, "speed_m_s": None, "heading_change_deg": None,
             "duty_factor": None, "upright": None, "forward": None, "com_start_m": None, "com_end_m": None,
             "cpu_s": round(cpu, 2), "wall_s": round(wall, 2)}
        if j:
            for k in ("sim_time_s", "distance_m", "speed_m_s", "heading_change_deg", "duty_factor", "upright",
                      "forward"):
                m[k] = j.get(k)
        if err and m["status"] != "ok":
            m["stderr_tail"] = scrub(err.splitlines()[-1][:300])
        if com and os.path.exists(log):
            L = self.pylog()
            if L:
                try:
                    c = L.read(log).com_m
                    if len(c):
                        m["com_start_m"] = [float(c[0][0]), float(c[0][1])]
                        m["com_end_m"] = [float(c[-1][0]), float(c[-1][1])]
                except Exception as e:  # a corrupt log: no COM, said so
                    m["log_error"] = scrub(str(e))[:300]
            os.remove(log)
        return m


# ------------------------------------------------------------------------------- the tool
def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        part = part.strip()
        m = re.fullmatch(r"(\d+)\.\.(\d+)", part) or re.fullmatch(r"(\d+)-(\d+)", part)
        if m:
            a, b = int(m.group(1)), int(m.group(2))
            if b < a:
                raise GuardInputError(f"--seeds: empty range {part!r}")
            seeds += list(range(a, b + 1))
        elif re.fullmatch(r"\d+", part):
            seeds.append(int(part))
        else:
            raise GuardInputError(f"--seeds: {part!r} is not a seed or a range A..B (e.g. 1,2 or 1..8)")
    if len(set(seeds)) != len(seeds):
        raise GuardInputError(f"--seeds: a seed is given twice ({text})")
    return seeds


def parse_trials(text, default):
    if not text:
        return list(default)
    out = []
    for t in text.split(","):
        t = t.strip()
        if t in ("trajectory", "statistical"):
            out += [x for x in TRIALS if TRIALS[x][0] == t and x not in out]
        elif t == "all":
            out += [x for x in TRIALS if x not in out]
        elif t in TRIALS:
            if t not in out:
                out.append(t)
        else:
            raise GuardInputError(f"unknown trial {t!r}; the guarded trials: {', '.join(TRIALS)} (or trajectory, "
                                  "statistical, all)")
    return out


def default_settings(trial):
    return list(SCATTER) if TRIALS[trial][0] == "trajectory" else [PRIMARY, CALIBRATION]


class Guard:
    def __init__(self, a):
        self.a = a
        self.self_test = a.duration is not None
        self.sim = Simulator(a.build_dir, a.work, a.config_dir, a.trial_timeout)
        self.results = {"tool": "bench/guard.py", "mode": a.mode, "self_test": self.self_test,
                        "verdict_is_valid": not self.self_test,
                        "date": time.strftime("%Y-%m-%d %H:%M:%S"), "git": git_line(), "machine": machine_line(),
                        "references_dir": a.references, "bounds": {
                            "com_pct_of_distance": COM_PCT, "duty_pts": DUTY_PTS, "heading_floor_deg": HEAD_FLOOR_DEG,
                            "speed_pct": SPEED_PCT, "se_factor": SE_FACTOR},
                        "reference_settings": REFERENCES, "trials": {}}
        self.facts = {}
        self.keys = {}

    # ---------------------------------------------------------------- plan and references
    def seeds_of(self, trial):
        return self.a.trajectory_seeds if TRIALS[trial][0] == "trajectory" else self.a.statistical_seeds

    def duration(self, trial):
        if trial not in self.facts:
            self.facts[trial] = self.sim.trial_facts(trial)
        return self.a.duration if self.self_test else self.facts[trial][0]

    def environment(self, trial):
        self.duration(trial)
        return self.facts[trial][1]

    def key(self, trial, setting):
        if (trial, setting) not in self.keys:
            self.keys[trial, setting] = self.sim.key(trial, REFERENCES[setting], self.duration(trial))
        return self.keys[trial, setting][0]

    def plan(self, trials, settings_of):
        """[(trial, setting, seed)] of the references these trials need, in run order."""
        return [(t, s, seed) for t in trials for s in settings_of(t) for seed in self.seeds_of(t)]

    def audit(self, plan):
        """{(trial, setting, seed): (state, metrics, reasons)}."""
        return {(t, s, seed): read_ref(self.a.references, t, s, seed, self.key(t, s)) for t, s, seed in plan}

    def rate(self, trial, setting, audit):
        """CPU s per simulated s of a reference run: this trial's stored ones, else its environment's,
        else the prior."""
        def rates(pred):
            return [m["cpu_s"] / m["sim_time_s"] for (t, s, _), (st, m, _) in audit.items()
                    if m and s == setting and pred(t) and finite(m.get("cpu_s")) and finite(m.get("sim_time_s"))
                    and m["sim_time_s"] > 0]
        own = rates(lambda t: t == trial)
        if own:
            return statistics.fmean(own)
        env = self.environment(trial)
        same = rates(lambda t: t in self.facts and self.facts[t][1] == env)
        if same:
            return statistics.fmean(same)
        return PRIOR_RATES.get(env, PRIOR_RATES["ground"]).get(setting, 40.0)

    def report_audit(self, plan, audit, quiet_valid=False):
        """Prints one row per (trial, setting); returns the (trial, setting, seed, state) not valid."""
        bad = []
        rows = {}
        for t, s, seed in plan:
            rows.setdefault((t, s), []).append((seed, audit[t, s, seed]))
        for (t, s), items in rows.items():
            valid = [seed for seed, (st, _, _) in items if st == "valid"]
            missing = [seed for seed, (st, _, _) in items if st == "missing"]
            stale = [(seed, why) for seed, (st, _, why) in items if st == "stale"]
            bad += [(t, s, seed, "missing") for seed in missing] + [(t, s, seed, "stale") for seed, _ in stale]
            stopped = [f"{seed} {m['status']}" for seed, (st, m, _) in items if st == "valid" and m.get("status") != "ok"]
            if quiet_valid and not missing and not stale:
                continue
            line = f"   {t:22s} ref {s:5s} {self.duration(t):4g} s  done {seeds_text(valid) or '-':8s}"
            if missing:
                line += f"  missing {seeds_text(missing)}"
            if stale:
                line += f"  STALE {seeds_text([x for x, _ in stale])} ({stale[0][1][0]}" + \
                        (f"; {'; '.join(stale[0][1][1:])}" if len(stale[0][1]) > 1 else "") + ")"
            if stopped:
                line += f"  (stopped early: {', '.join(stopped)})"
            say(line)
        return bad

    def cpu_left(self, todo, audit):
        return sum(self.rate(t, s, audit) * self.duration(t) for t, s, _ in todo)

    def make_references(self, todo, audit):
        """Runs the (trial, setting, seed) of todo one at a time, storing each result as soon as it ends.
        Returns the number of runs that produced no result."""
        if not todo:
            say("   every reference asked for is stored and valid: nothing to run")
            return 0
        left = self.cpu_left(todo, audit)
        say(f"   running {len(todo)} reference trial(s), {sum(self.duration(t) for t, _, _ in todo):g} simulated s, "
            f"one at a time; estimated {fmt_cpu(left)} of CPU (rates per simulated s: stored runs of the trial, else "
            "of its environment, else the priors in bench/guard.py)")
        failed = 0
        wall_per_cpu = []
        t_start = time.time()
        for i, (t, s, seed) in enumerate(todo, 1):
            d = self.duration(t)
            m = self.sim.run(t, REFERENCES[s], seed, d, com=TRIALS[t][0] == "trajectory")
            ok = True
            if m["status"].startswith("no_summary") or m["status"] == "timed_out":
                say(f"   [{i}/{len(todo)}] ref {t} {s} seed {seed}: NO RESULT ({m['status']}: "
                    f"{m.get('stderr_tail', '')}); nothing stored, going on")
                ok = False
            elif TRIALS[t][0] == "trajectory" and not m["com_end_m"]:
                say(f"   [{i}/{len(todo)}] ref {t} {s} seed {seed}: no COM from the log "
                    f"({self.sim.pylog_error or m.get('log_error')}); nothing stored, going on")
                ok = False
            if not ok:
                failed += 1
                continue
            m["cpu_per_sim_s"] = round(m["cpu_s"] / m["sim_time_s"], 2) if finite(m.get("sim_time_s")) and \
                m["sim_time_s"] > 0 else None
            made = {"date": time.strftime("%Y-%m-%d"), "git": git_line(),
                    "machine": re.sub(r", load average.*", "", machine_line())}
            extra = f" --duration {self.a.duration:g}" if self.self_test else ""
            p = write_ref(self.a.references, t, s, seed, self.key(t, s), m, made, remake_extra=extra)
            audit[t, s, seed] = ("valid", m, [])
            if m["cpu_s"] > 0:
                wall_per_cpu.append(m["wall_s"] / m["cpu_s"])
            rest = todo[i:]
            left = self.cpu_left(rest, audit)
            ratio = max(1.0, statistics.median(wall_per_cpu)) if wall_per_cpu else 1.0
            eta = time.strftime("%H:%M", time.localtime(time.time() + left * ratio))
            early = "" if m["status"] == "ok" else f" (stopped early at {m.get('sim_time_s')} s)"
            say(f"   [{i}/{len(todo)}] ref {t} {s} seed {seed} {d:g} s: {m['status']}{early}, {m['cpu_s']:.0f} s CPU "
                f"({m['cpu_per_sim_s']} per simulated s), {m['wall_s']:.0f} s wall -> {os.path.relpath(p)}; "
                f"left {len(rest)} run(s), ~{fmt_cpu(left)} CPU, ETA {eta} (~{fmt_cpu(left * ratio)} wall; "
                f"{fmt_cpu(time.time() - t_start)} so far)")
            if TRIALS[t][0] == "trajectory" and m["status"] != "ok":
                say(f"   WARNING: the trajectory reference {t} {s} seed {seed} stopped early ({m['status']}): this seed "
                    "cannot guard a trajectory; use other --trajectory-seeds")
            if self.sim.binaries_changed():
                say("   WARNING: the build changed while the references ran (someone rebuilt it); the references "
                    "are not keyed by the binaries: check that the rebuild did not change the reference physics")
        return failed

    def ensure_references(self, plan):
        """{(trial, setting, seed): metrics}, or GuardInputError naming the missing and stale references
        and the commands that make them (self-test and --remake: made first)."""
        audit = self.audit(plan)
        say(f"\n== references ({'self-test store ' if self.self_test else ''}{self.a.references})")
        bad = self.report_audit(plan, audit, quiet_valid=not self.a.verbose)
        if bad:
            todo = [(t, s, seed) for t, s, seed, _ in bad]
            if self.a.remake or self.self_test:
                say("   self-test: making the missing short references" if self.self_test else
                    "   --remake: making the missing and stale references first")
                self.make_references(todo, audit)
                audit = self.audit(plan)
            else:
                cmds = []
                for t in dict.fromkeys(t for t, _, _, _ in bad):
                    mine = [(s, seed, st) for tt, s, seed, st in bad if tt == t]
                    cmds.append(remake_command([t], list(dict.fromkeys(s for s, _, _ in mine)),
                                               sorted({seed for _, seed, _ in mine}),
                                               remake=any(st == "stale" for _, _, st in mine)))
                raise GuardInputError(
                    f"{len(bad)} reference run(s) missing or stale (listed above; ~{fmt_cpu(self.cpu_left(todo, audit))} "
                    "of CPU to make); no verdict until they are made. They are not made silently; make them with\n     "
                    + "\n     ".join(cmds) + "\n   (or give --remake to make them before this check)")
        else:
            say(f"   {len(plan)} reference run(s) stored, every key matches the current model and trial configs")
        refs = {}
        for t, s, seed in plan:
            st, m, why = audit[t, s, seed]
            if st != "valid":
                raise GuardInputError(f"reference {t} {s} seed {seed} is still {st} after making it")
            refs[t, s, seed] = m
        return refs

    # --------------------------------------------------------------------------- verdicts
    def run_candidate(self, trials, sets):
        runs = {}
        todo = [(t, seed) for t in trials for seed in self.seeds_of(t)]
        say(f"\n== candidate runs: {len(todo)} trial(s), one at a time")
        for i, (t, seed) in enumerate(todo, 1):
            d = self.duration(t)
            m = self.sim.run(t, sets, seed, d, com=TRIALS[t][0] == "trajectory")
            if TRIALS[t][0] == "trajectory" and m["status"] == "ok" and not m["com_end_m"]:
                raise GuardInputError(f"{t} seed {seed}: no COM from the log "
                                      f"({self.sim.pylog_error or m.get('log_error')})")
            runs[t, seed] = m
            say(f"   [{i}/{len(todo)}] {t} seed {seed} {d:g} s: {m['status']}, {m['cpu_s']:.1f} s CPU, "
                f"{m['wall_s']:.1f} s wall" + (f" ({m['stderr_tail']})" if m.get("stderr_tail") else ""))
        if self.sim.binaries_changed():
            say("   WARNING: the build changed during the candidate runs: they are of different binaries")
        return runs

    def guard_trial(self, t, cand, refs, cand_label):
        seeds = self.seeds_of(t)
        d = self.duration(t)
        if TRIALS[t][0] == "trajectory":
            per = {seed: trajectory_seed(cand[seed], {s: refs[t, s, seed] for s in SCATTER}) for seed in seeds}
            ok = print_trajectory(t, d, seeds, per)
            return {"guard": "trajectory", "duration_s": d, "seeds": seeds, "per_seed": per, "pass": ok}, ""
        ref = {seed: refs[t, PRIMARY, seed] for seed in seeds}
        r = statistical_trial(cand, ref, seeds, min_seeds=1 if self.self_test else MIN_STATISTICAL_SEEDS)
        print_statistical(t, d, r, cand, ref, cand_label=cand_label)
        r.update(guard="statistical", duration_s=d, per_seed={s: {"candidate": cand[s], "reference": ref[s]}
                                                              for s in seeds})
        return r, f" (2-SE test: {'within' if r['two_se_pass'] else 'outside'})"

    def summary(self, rows, what):
        say(f"\n== summary ({what})")
        say(f"   {'trial':22s} {'guard':11s} {'s':>4s} {'seeds':8s} verdict")
        for t, g, ok, extra in rows:
            say(f"   {t:22s} {g:11s} {self.duration(t):4g} {seeds_text(self.seeds_of(t)):8s} "
                f"{'PASS' if ok else 'FAIL'}{extra}")
        return sum(1 for r in rows if not r[2])

    def banner(self):
        if self.self_test:
            say("   " + "!" * 95)
            say(f"   !!! SELF-TEST with --duration {self.a.duration:g} s: NOT A GUARD VERDICT. The guards need full-length "
                "trials;\n   !!! references from the self-test store (" + self.a.references + ")")
            say("   " + "!" * 95)

    # ----------------------------------------------------------------------------- modes
    def check(self, trials):
        sets = self.a.set or []
        say(f"   candidate: {' '.join('--set ' + s for s in sets) if sets else '(no --set: the default physics)'}")
        for t in trials:   # the simulator must accept the candidate on every trial before anything runs
            text = self.sim.print_config(t, sets, seed=0, duration=self.duration(t))
            self.key(t, PRIMARY)
            if without_simulation(text) != self.keys[t, PRIMARY][1]:
                say(f"   WARNING: {t}: the candidate's --set changes more than the simulation: section; it is "
                    "compared with references of the unchanged trial")
        self.results["candidate_sets"] = sets
        plan = self.plan(trials, lambda t: SCATTER if TRIALS[t][0] == "trajectory" else (PRIMARY,))
        refs = self.ensure_references(plan)
        self.record_keys(plan)
        cand = self.run_candidate(trials, sets)
        rows = []
        for t in trials:
            r, extra = self.guard_trial(t, {seed: cand[t, seed] for seed in self.seeds_of(t)}, refs, "candidate")
            self.results["trials"][t] = r
            rows.append((t, r["guard"], r["pass"], extra))
        n_fail = self.summary(rows, "candidate " + (" ".join(sets) or "(default physics)"))
        return self.finish(n_fail, len(rows))

    def calibrate(self, trials):
        say(f"   calibration: the reference at accuracy {CALIBRATION} as the candidate, against the one at {PRIMARY} "
            f"(both stored); it must pass")
        plan = self.plan(trials, lambda t: SCATTER if TRIALS[t][0] == "trajectory" else (PRIMARY, CALIBRATION))
        refs = self.ensure_references(plan)
        self.record_keys(plan)
        rows = []
        for t in trials:
            cand = {seed: refs[t, CALIBRATION, seed] for seed in self.seeds_of(t)}
            r, extra = self.guard_trial(t, cand, refs, f"reference {CALIBRATION}")
            self.results["trials"][t] = r
            rows.append((t, r["guard"], r["pass"], extra))
        n_fail = self.summary(rows, f"calibration: {CALIBRATION} vs {PRIMARY}")
        if n_fail:
            say(f"   the guard fails its own references: {n_fail} trial(s) fail with the {CALIBRATION} reference as the "
                "candidate (too few seeds, or the bound is tighter than the references' own disagreement)")
        return self.finish(n_fail, len(rows))

    def references(self, trials):
        settings = self.a.settings
        plan = self.plan(trials, lambda t: [s for s in (settings or default_settings(t))])
        audit = self.audit(plan)
        say(f"\n== references in {self.a.references}")
        bad = self.report_audit(plan, audit)
        stale = [(t, s, seed) for t, s, seed, st in bad if st == "stale"]
        if stale and not (self.a.remake or self.a.force):
            raise GuardInputError(f"{len(stale)} stale reference run(s) (listed above): give --remake to make them "
                                  "again (the stale files are replaced), or restore the inputs they were made of")
        todo = plan if self.a.force else [(t, s, seed) for t, s, seed, _ in bad]
        if self.a.dry_run:
            say(f"   --dry-run: {len(todo)} run(s) would be made, ~{fmt_cpu(self.cpu_left(todo, audit))} of CPU")
            return 0
        failed = self.make_references(todo, audit)
        self.record_keys(plan)
        if failed:
            say(f"   {failed} run(s) produced no result (above); run the same command again to retry them")
            return 1
        return 0

    def status(self, trials):
        plan = self.plan(trials, lambda t: self.a.settings or default_settings(t))
        audit = self.audit(plan)
        say(f"\n== references in {self.a.references} (the plan: trajectory trials {', '.join(SCATTER)} on seeds "
            f"{seeds_text(self.a.trajectory_seeds)}; statistical trials {PRIMARY} and {CALIBRATION} on seeds "
            f"{seeds_text(self.a.statistical_seeds)})")
        bad = self.report_audit(plan, audit)
        done = [(k, m) for k, (st, m, _) in audit.items() if st == "valid"]
        spent = sum(m.get("cpu_s") or 0 for _, m in done)
        todo = [(t, s, seed) for t, s, seed, _ in bad]
        left = self.cpu_left(todo, audit)
        say(f"   done {len(done)} of {len(plan)} run(s) ({fmt_cpu(spent)} of CPU spent on them); missing "
            f"{sum(1 for b in bad if b[3] == 'missing')}, stale {sum(1 for b in bad if b[3] == 'stale')}")
        say(f"   CPU time left: ~{fmt_cpu(left)} ({len(todo)} run(s), {sum(self.duration(t) for t, _, _ in todo):g} "
            "simulated s; per simulated s: stored runs of the trial, else of its environment, else the priors); "
            f"the whole plan ~{fmt_cpu(left + spent)}")
        rates = {}
        for t, s, _ in plan:
            rates.setdefault(s, {})[self.environment(t)] = self.rate(t, s, audit)
        say("   CPU s per simulated s used: " + "; ".join(
            f"{s} " + ", ".join(f"{e} {r:.0f}" for e, r in sorted(v.items())) for s, v in rates.items()))
        if todo:
            say("   to make what is missing (resumable: stop any time, run again; a subset with --trials/--seeds):")
            stale_trials = {t for t, _, _, st in bad if st == "stale"}
            ts = list(dict.fromkeys(t for t, _, _ in todo))
            ts = ["all"] if ts == list(TRIALS) else ts
            say(f"     nice -n 10 {remake_command(ts, self.a.settings, None, remake=bool(stale_trials))}")
        self.record_keys(plan)
        self.results["status"] = {"planned": len(plan), "done": len(done), "missing_or_stale": len(bad),
                                  "cpu_left_s": left, "cpu_spent_s": spent}
        return 1 if bad else 0

    def record_keys(self, plan):
        for t, s, _ in plan:
            tr = self.results["trials"].setdefault(t, {})
            tr.setdefault("reference_keys", {})[s] = self.key(t, s)
            tr["duration_s"] = self.duration(t)

    def finish(self, n_fail, n):
        if self.self_test:
            self.banner()
            say(f"   self-test result: {n - n_fail} of {n} trial(s) within the bounds at {self.a.duration:g} s "
                "(NOT a guard verdict)")
        else:
            say(f"   verdict: {'PASS' if not n_fail else 'FAIL'} ({n - n_fail} of {n} guarded trial(s) pass)")
        return 1 if n_fail else 0


def sanitize(x):
    """NaN and infinities as null (valid JSON)."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {str(k): sanitize(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [sanitize(v) for v in x]
    return x


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(prog=COMMAND, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=("check", "calibrate", "references", "status"))
    ap.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="check: the candidate, as salamander-sim --set (repeatable), e.g. "
                         "--set simulation.integrator=implicit_euler --set simulation.substeps_ground=4")
    ap.add_argument("--trials", default=None,
                    help="comma-separated trials, or trajectory, statistical, all (default all). Known: "
                         + ", ".join(TRIALS))
    ap.add_argument("--seeds", default=None, help="seeds of every selected trial, e.g. 1,2 or 1..8")
    ap.add_argument("--trajectory-seeds", default=None,
                    help=f"seeds of the trajectory guard (default {seeds_text(TRAJECTORY_SEEDS)}, at least "
                         f"{MIN_TRAJECTORY_SEEDS} for a verdict)")
    ap.add_argument("--statistical-seeds", default=None,
                    help=f"seeds of the statistical guard (default {seeds_text(STATISTICAL_SEEDS)}, at least "
                         f"{MIN_STATISTICAL_SEEDS} for a verdict)")
    ap.add_argument("--settings", default=None,
                    help=f"references/status: which reference settings ({', '.join(REFERENCES)}; default "
                         f"{', '.join(SCATTER)} for trajectory trials, {PRIMARY},{CALIBRATION} for statistical ones)")
    ap.add_argument("--remake", action="store_true",
                    help="references: also make the stale ones again (replacing them); check/calibrate: make the "
                         "missing and stale references first (hours of CPU for the full set)")
    ap.add_argument("--force", action="store_true", help="references: run every selected reference again")
    ap.add_argument("--dry-run", action="store_true", help="references: only say what would be run and its CPU cost")
    ap.add_argument("--references", default=None,
                    help="reference directory (default bench/references; with --duration <build>/guard-selftest/"
                         "references)")
    ap.add_argument("--config-dir", default=None,
                    help="where trials/NAME.yaml and model/salamander.yaml are read (default the source tree's "
                         "config/; the tests use copies)")
    ap.add_argument("--duration", type=float, default=None,
                    help="SELF-TEST ONLY: simulated seconds of every trial; the result is NOT a guard verdict")
    ap.add_argument("--build-dir", default=None,
                    help="build tree with tools/salamander-sim (default: $SALAMANDER_BUILD_DIR, else build/ or "
                         "build-bench/)")
    ap.add_argument("--trial-timeout", type=float, default=None, help="kill a trial after S wall seconds")
    ap.add_argument("--json", default=None, metavar="FILE", help="write every figure as JSON")
    ap.add_argument("--work", default=None, help="work directory (default: a temporary one, removed at the end)")
    ap.add_argument("-v", "--verbose", action="store_true", help="list the valid references too")
    if "--quick" in argv:
        say(f"{COMMAND}: error: the accuracy guards never run on --quick trials: they need full-length trials "
            "(docs/performance.md, 'Accuracy guards of the implicit stepper')")
        return 2
    a = ap.parse_args(argv)
    say(f"== {COMMAND} {a.mode} ({git_line()}), {time.strftime('%Y-%m-%d %H:%M:%S')}")
    holder = {}
    code = 2
    error = None
    keep_work = a.work is not None
    try:
        code = run(a, holder)
    except GuardInputError as e:
        error = str(e)
        say(f"\n{COMMAND}: error: {e}")
        code = 2
    except KeyboardInterrupt:
        error = "interrupted"
        say(f"\n{COMMAND}: interrupted (every reference run that had ended is stored)")
        code = 130
    finally:
        if a.json:
            res = holder["guard"].results if "guard" in holder else {"tool": "bench/guard.py", "mode": a.mode}
            res["exit_code"] = code
            res["error"] = error
            tmp = a.json + ".tmp"
            with open(tmp, "w") as fh:
                json.dump(sanitize(res), fh, indent=1, default=str)
                fh.write("\n")
            os.replace(tmp, a.json)
            say(f"   figures written to {a.json}")
        if a.work and not keep_work:
            shutil.rmtree(a.work, ignore_errors=True)
    say(f"   exit {code}")
    return code


def run(a, holder):
    trials = parse_trials(a.trials, list(TRIALS))
    if a.settings:
        a.settings = [s.strip() for s in a.settings.split(",")]
        for s in a.settings:
            if s not in REFERENCES:
                raise GuardInputError(f"unknown reference setting {s!r}; known: {', '.join(REFERENCES)}")
        if a.mode in ("check", "calibrate"):
            raise GuardInputError(f"--settings is for references and status; {a.mode} uses the settings it needs")
    a.trajectory_seeds = parse_seeds(a.trajectory_seeds or a.seeds or seeds_text(TRAJECTORY_SEEDS))
    a.statistical_seeds = parse_seeds(a.statistical_seeds or a.seeds or seeds_text(STATISTICAL_SEEDS))
    self_test = a.duration is not None
    if self_test and not (a.duration > 0):
        raise GuardInputError(f"--duration {a.duration:g}: give a positive number of seconds")
    if a.mode in ("check", "calibrate") and not self_test:
        if any(TRIALS[t][0] == "trajectory" for t in trials) and len(a.trajectory_seeds) < MIN_TRAJECTORY_SEEDS:
            raise GuardInputError(f"the trajectory guard needs at least {MIN_TRAJECTORY_SEEDS} seeds "
                                  f"(given {seeds_text(a.trajectory_seeds)})")
        if any(TRIALS[t][0] == "statistical" for t in trials) and len(a.statistical_seeds) < MIN_STATISTICAL_SEEDS:
            raise GuardInputError(f"the statistical guard needs at least {MIN_STATISTICAL_SEEDS} seeds "
                                  f"(given {seeds_text(a.statistical_seeds)})")
    if a.set and a.mode != "check":
        raise GuardInputError(f"--set is the candidate of check; {a.mode} takes none")
    for s in a.set or []:
        if "=" not in s:
            raise GuardInputError(f"--set {s!r}: expected KEY=VALUE")
        if s.split("=", 1)[0].strip() in ("trial.seed", "trial.duration_s"):
            raise GuardInputError(f"--set {s!r}: the guard sets the seeds and durations itself")
    a.build_dir = os.path.abspath(a.build_dir or default_build_dir())
    a.config_dir = os.path.abspath(a.config_dir or os.path.join(ROOT, "config"))
    if a.references is None:
        a.references = os.path.join(a.build_dir, "guard-selftest", "references") if self_test else COMMITTED_REFS
    a.references = os.path.abspath(a.references)
    if self_test and os.path.realpath(a.references).startswith(os.path.realpath(COMMITTED_REFS)):
        raise GuardInputError("--duration (a self-test) may not write its short references into the committed "
                              "bench/references/; give another --references or none")
    a.work = a.work or tempfile.mkdtemp(prefix="salamander-guard-")
    os.makedirs(a.work, exist_ok=True)
    g = Guard(a)
    holder["guard"] = g
    say(f"   machine: {machine_line()}")
    say(f"   build: {a.build_dir}; trials run one at a time; inputs: {a.config_dir}/trials/*.yaml and "
        "model/salamander.yaml, copied at the start")
    g.banner()
    g.sim.check()
    g.sim.snapshot(trials)
    if any(TRIALS[t][0] == "trajectory" for t in trials) and a.mode in ("check", "references", "calibrate") \
            and not g.sim.pylog():
        raise GuardInputError(f"the trajectory guard reads the COM from the telemetry log: {g.sim.pylog_error}")
    g.results["trial_list"] = trials
    g.results["seeds"] = {"trajectory": a.trajectory_seeds, "statistical": a.statistical_seeds}
    say("   trials: " + ", ".join(f"{t} {g.duration(t):g} s ({TRIALS[t][0]})" for t in trials))
    mode = {"check": g.check, "calibrate": g.calibrate, "references": g.references, "status": g.status}[a.mode]
    return mode(trials)


if __name__ == "__main__":
    sys.exit(main())
