#!/usr/bin/env python3
"""libsalamander speed benchmark (docs/performance.md). Run it through bench/run.sh.

Sections (all by default; --only picks some):
  speed    real-time factor, control steps per wall second and us per control step of
           salamander-sim trials (prescribed and cpg plugins, ground and water), logging off
           and on, medians [min - max] of --runs runs, run serially and pinned to one core
  profile  time split from callgrind instruction counts of a short walking trial
           (mechanics, contact, muscles, water, controller, sensors, recording, telemetry)
  peers    the same body in MuJoCo (bench/peers/, original and Table 2 joint constants),
           and our steps/s / MuJoCo's; ODE rows only when libode-dev is installed
  guard    accuracy of each timed setting against converged reference runs of the same trial
           (smaller integrator tolerance): COM end point, duty factors, heading over the last cycle
  settings explored physics and integrator settings (fixed steps, looser tolerance, friction
           transition velocity, elastic friction) on walking and trotting: speed beside the guard
           against the default physics' references and against the setting's own converged run

Only the standard library is needed for speed and profile; the guard reads the telemetry
logs with the project's Python package (<build>/lcmtypes/python, needs numpy); the peers
section uses a venv (default build/bench-venv, created with pip on first use).
"""
import argparse
import glob
import hashlib
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BENCH_VERSION = "3"

# (config name, plugin, environment); the config files live in config/trials/.
CONFIGS = [
    ("walking", "prescribed", "ground"),
    ("trotting", "prescribed", "ground"),
    ("swimming", "prescribed", "water"),
    ("cpg-walking", "cpg", "ground"),
    ("cpg-swimming", "cpg", "water"),
]
# Converged references for the accuracy guard: the first is the primary reference; all of
# them differ from the default physics only in the integrator tolerance or step.
DEFAULT_REFS = ["accuracy=1e-5", "accuracy=2e-5", "accuracy=5e-6"]
# heading goal: |default - references' mean| <= their scatter, or this when they agree closer
HEAD_FLOOR_DEG = 0.5
# Explored settings (section "settings"): each is timed on SETTINGS_CONFIGS and guarded against
# the default physics' references (the foundation's physics) and against its own converged run.
# name: (model overrides {ground key: value}, --set overrides, own converged reference overrides)
ELASTIC = {"friction_model": "elastic", "friction_stiffness_N_m": 300.0, "friction_damping_N_s_m": 0.3}
SETTINGS = [
    ("default (adaptive SEE2, 1e-2)", {}, [], ["simulation.accuracy=1e-5"]),
    ("fixed SEE1 50 us", {}, ["simulation.integrator=semi_explicit_euler", "simulation.fixed_step_s=5e-05"],
     ["simulation.integrator=semi_explicit_euler", "simulation.fixed_step_s=1.25e-05"]),
    ("fixed SEE2 100 us", {}, ["simulation.fixed_step_s=0.0001"], ["simulation.fixed_step_s=2.5e-05"]),
    ("adaptive SEE2, 5e-2", {}, ["simulation.accuracy=0.05"], ["simulation.accuracy=1e-5"]),
    ("v_t 0.03 m/s", {"transition_velocity_m_s": 0.03}, [], ["simulation.accuracy=1e-5"]),
    ("elastic friction, adaptive", ELASTIC, [], ["simulation.accuracy=1e-5"]),
    ("elastic friction, SEE1 250 us", ELASTIC,
     ["simulation.integrator=semi_explicit_euler", "simulation.fixed_step_s=0.00025"],
     ["simulation.integrator=semi_explicit_euler", "simulation.fixed_step_s=6.25e-05"]),
]
IMPLICIT = ["simulation.integrator=implicit_euler"]
IMPLICIT_CONVERGED = IMPLICIT + ["simulation.substeps_ground=64", "simulation.substeps_water=64"]
SETTINGS += [
    ("implicit_euler, 4 sub-steps", {}, IMPLICIT, IMPLICIT_CONVERGED),
    ("implicit_euler fast, 1 sub-step", {}, IMPLICIT + ["simulation.substeps_ground=1"], IMPLICIT_CONVERGED),
]
MULTIRATE = ["simulation.integrator=implicit_multirate"]
SETTINGS += [
    ("implicit_multirate, 4 sub-steps", {}, MULTIRATE, IMPLICIT_CONVERGED),
    ("implicit_multirate, 8 sub-steps", {}, MULTIRATE + ["simulation.substeps_ground=8"], IMPLICIT_CONVERGED),
]
SETTINGS_CONFIGS = ["walking", "trotting"]
MUJOCO_VERSION = "4.0.1"
LIMBS = ("lf", "rf", "lh", "rh")


# ------------------------------------------------------------------------------------ utils
def say(*a):
    print(*a, flush=True)


def med_min_max(xs):
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    if not xs:
        return None
    return statistics.median(xs), min(xs), max(xs)


def fmt_mmm(t, fmt="{:.3g}"):
    if t is None:
        return "n/a"
    m, lo, hi = t
    return (fmt + " [" + fmt + " .. " + fmt + "]").format(m, lo, hi)


def fmt_int(x):
    return f"{x:,.0f}"


def sha256_files(paths):
    h = hashlib.sha256()
    for p in paths:
        h.update(p.encode())
        try:
            with open(p, "rb") as fh:
                for chunk in iter(lambda: fh.read(1 << 20), b""):
                    h.update(chunk)
        except OSError:
            h.update(b"<missing>")
    return h.hexdigest()


class Bench:
    def __init__(self, a):
        self.a = a
        self.build = a.build_dir
        self.sim = os.path.join(self.build, "tools", "salamander-sim")
        self.work = a.work or tempfile.mkdtemp(prefix="salamander-bench-")
        os.makedirs(self.work, exist_ok=True)
        self.pin = []
        self.pin_note = "not pinned"
        if shutil.which("taskset") and a.cpu >= 0:
            try:
                allowed = os.sched_getaffinity(0)
            except AttributeError:
                allowed = set()
            if a.cpu in allowed:
                self.pin = ["taskset", "-c", str(a.cpu)]
                self.pin_note = f"pinned: taskset -c {a.cpu}"
            else:
                self.pin_note = f"not pinned (CPU {a.cpu} not in the allowed set {sorted(allowed)})"
        elif a.cpu >= 0:
            self.pin_note = "not pinned (no taskset)"
        self.results = {"speed": {}, "guard": {}, "profile": None, "peers": None,
                        "settings": {}, "missing": []}
        self.logs = {}        # config -> a kept log of a log-on timing run
        self.default_runs = {}  # config -> that run's result
        self.problems = []    # smoke-check failures
        self._pylog = None
        self.inputs = os.path.join(self.work, "inputs")
        self.model_file = None

    def snapshot_inputs(self):
        """Copies the trial configs and the model file into the work directory: every run of
        this benchmark reads the same inputs even while someone edits config/ (the source tree
        is shared)."""
        os.makedirs(os.path.join(self.inputs, "trials"), exist_ok=True)
        names = {c[0] for c in self.configs()} | {"walking", "cpg-walking"}
        for n in sorted(names):
            src = os.path.join(ROOT, "config", "trials", n + ".yaml")
            if os.path.exists(src):
                shutil.copy(src, os.path.join(self.inputs, "trials", n + ".yaml"))
        src = os.path.join(ROOT, "config", "model", "salamander.yaml")
        if os.path.exists(src):
            self.model_file = os.path.join(self.inputs, "salamander.yaml")
            shutil.copy(src, self.model_file)
        self.bin_hash = self.binaries_hash()

    def binaries(self):
        return ([self.sim] + sorted(glob.glob(os.path.join(self.build, "libsalamander", "libsalamander.so*")))
                + sorted(glob.glob(os.path.join(self.build, "plugins-out", "*.so"))))

    def binaries_hash(self):
        return sha256_files(self.binaries())

    def check_binaries(self, where):
        if self.binaries_hash() != self.bin_hash:
            say(f"   WARNING: the build changed during the benchmark ({where}): someone rebuilt {self.build}; "
                "figures before and after are of different binaries")
            self.bin_hash = self.binaries_hash()

    # -------------------------------------------------------------------- salamander-sim
    def config_path(self, name):
        """The snapshot of config/trials/NAME.yaml (the source file before the snapshot)."""
        snap = os.path.join(self.inputs, "trials", name + ".yaml")
        return snap if os.path.exists(snap) else os.path.join(ROOT, "config", "trials", name + ".yaml")

    def model_args(self):
        return ["--model", self.model_file] if self.model_file else []

    def run_sim(self, cfg, duration, log=None, sets=(), summary=None, pin=True, timeout=None, model=None):
        summary = summary or os.path.join(self.work, "summary.json")
        timing = os.path.join(self.work, "timing.json")
        for f in (summary, timing):
            if os.path.exists(f):
                os.remove(f)
        margs = ["--model", model] if model else self.model_args()
        cmd = (self.pin if pin else []) + [self.sim, "--config", self.config_path(cfg)] + margs + [
            "--duration", f"{duration:g}", "--quiet", "--summary-json", summary, "--timing-json", timing]
        for s in sets:
            cmd += ["--set", s]
        if log:
            if os.path.exists(log):
                os.remove(log)
            cmd += ["--log", log]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)
        wall = time.perf_counter() - t0
        r = {"rc": p.returncode, "wall_process_s": wall, "stderr": p.stderr.strip(), "cmd": cmd}
        try:
            with open(summary) as fh:
                j = json.load(fh)
        except (OSError, ValueError):
            j = None
        r["summary"] = j
        try:
            with open(timing) as fh:
                r["timing"] = json.load(fh)
        except (OSError, ValueError):
            r["timing"] = None
        if j:
            r["status"] = j.get("status", "?")
            r["rtf"] = j.get("real_time_factor")
            r["sim_time_s"] = j.get("sim_time_s")
            r["trial_wall_s"] = (r["sim_time_s"] / r["rtf"]) if r["rtf"] else None
        else:
            r["status"] = f"failed (exit {p.returncode})"
            r["rtf"] = r["sim_time_s"] = r["trial_wall_s"] = None
        if log and os.path.exists(log):
            r["log_bytes"] = os.path.getsize(log)
        return r

    def sim_settings(self, cfg):
        """control step, telemetry period, integrator and accuracy from --print-config."""
        p = subprocess.run([self.sim, "--config", self.config_path(cfg)] + self.model_args() + ["--print-config"],
                           stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        out = p.stdout

        def num(key, default):
            m = re.search(r"\b" + key + r":\s*([-+0-9.eE]+)", out)
            return float(m.group(1)) if m else default

        m = re.search(r"\bintegrator:\s*([A-Za-z0-9_]+)", out)
        return {"ok": p.returncode == 0, "error": p.stderr.strip().splitlines()[-1:] if p.returncode else [],
                "control_step_s": num("control_step_s", 1e-3), "telemetry_period_s": num("period_s", 5e-3),
                "accuracy": num("accuracy", float("nan")), "integrator": m.group(1) if m else "?",
                "max_step_s": num("max_step_s", 0.0)}

    # ----------------------------------------------------------------------------- speed
    def configs(self):
        names = self.a.configs.split(",") if self.a.configs else [c[0] for c in CONFIGS]
        known = {c[0]: c for c in CONFIGS}
        return [known.get(n, (n, "?", "?")) for n in names]

    def section_speed(self):
        a = self.a
        say(f"\n== 1. speed: {a.duration:g} s trials, {a.runs} run(s) per setting, log off/on interleaved, "
            f"{self.pin_note}")
        say("   RTF = simulated s per wall s (salamander-sim's own clock, trial loop only); steps/s = control "
            "ticks per wall s; us/step = wall us per control tick; wall = whole process incl. startup")
        hdr = (f"   {'config':13s} {'plugin':10s} {'env':6s} {'log':3s} {'RTF median [min .. max]':27s} "
               f"{'steps/s median [min .. max]':27s} {'us/step':>8s} {'wall s':>7s} {'log MB':>6s}  status")
        printed_hdr = False
        for name, plugin, env in self.configs():
            path = self.config_path(name)
            if not os.path.exists(path):
                say(f"   {name:13s} missing config: {os.path.relpath(path, ROOT)} (not written yet?) -- skipped")
                self.results["missing"].append(name)
                continue
            st = self.sim_settings(name)
            if not st["ok"]:
                say(f"   {name:13s} config error: {' '.join(st['error'])} -- skipped")
                self.results["missing"].append(name)
                continue
            self.results["settings"][name] = st
            if not printed_hdr:
                say(hdr)
                printed_hdr = True
            if not a.smoke:   # warm-up: page cache, plugin load (not timed)
                self.run_sim(name, min(0.2, a.duration))
            runs = {"off": [], "on": []}
            keep_log = os.path.join(self.work, f"{name}.lcmlog")
            for i in range(a.runs):
                for mode in ("off", "on"):
                    log = os.path.join(self.work, "run.lcmlog") if mode == "on" else None
                    r = self.run_sim(name, a.duration, log=log)
                    runs[mode].append(r)
                    if mode == "on" and log and os.path.exists(log):
                        if i == 0:
                            shutil.move(log, keep_log)
                            self.logs[name] = keep_log
                            self.default_runs[name] = r
                        else:
                            os.remove(log)
            dt = st["control_step_s"]
            res = {"plugin": plugin, "env": env, "control_step_s": dt}
            for mode in ("off", "on"):
                rs = runs[mode]
                rtf = [r["rtf"] for r in rs if r["status"] == "ok" and r["rtf"]]
                statuses = sorted({r["status"] for r in rs})
                rr = {"rtf": med_min_max(rtf), "statuses": statuses,
                      "steps_per_s": med_min_max([x / dt for x in rtf]),
                      "us_per_step": (1e6 * dt / statistics.median(rtf)) if rtf else None,
                      "wall_process_s": med_min_max([r["wall_process_s"] for r in rs]),
                      "log_MB": med_min_max([r.get("log_bytes", 0) / 1e6 for r in rs]) if mode == "on" else None,
                      "sim_time_s": [r["sim_time_s"] for r in rs], "n": len(rs),
                      "controller_us_per_tick": med_min_max([r["timing"]["controller_us_per_tick"] for r in rs
                                                             if r.get("timing")]),
                      "controller_share_pct": med_min_max([100 * r["timing"]["controller_share"] for r in rs
                                                           if r.get("timing")]),
                      "integrator_steps_per_tick": med_min_max([r["timing"]["integrator_steps"] * dt / r["sim_time_s"]
                                                                for r in rs if r.get("timing") and r["sim_time_s"]]),
                      "realizations_per_tick": med_min_max([r["timing"]["realizations"] * dt / r["sim_time_s"]
                                                            for r in rs if r.get("timing") and r["sim_time_s"]]),
                      "summary": rs[0]["summary"], "stderr": rs[0]["stderr"]}
                # a trial that stops early (diverged) still times what it ran
                if not rtf:
                    rtf_any = [r["rtf"] for r in rs if r["rtf"]]
                    rr["rtf"] = med_min_max(rtf_any)
                    rr["steps_per_s"] = med_min_max([x / dt for x in rtf_any])
                    rr["us_per_step"] = (1e6 * dt / statistics.median(rtf_any)) if rtf_any else None
                res[mode] = rr
                status = ",".join(statuses)
                if statuses != ["ok"]:
                    t = rs[0]["sim_time_s"]
                    status += f" at t={t:.3f} s" if t is not None else ""
                    if rs[0]["stderr"]:
                        status += " (" + rs[0]["stderr"].splitlines()[-1][:110] + ")"
                us = f"{rr['us_per_step']:8.0f}" if rr["us_per_step"] else f"{'n/a':>8s}"
                mb = f"{rr['log_MB'][0]:6.2f}" if rr["log_MB"] else f"{'':6s}"
                say(f"   {name:13s} {plugin:10s} {env:6s} {mode:3s} {fmt_mmm(rr['rtf'], '{:.3f}'):27s} "
                    f"{fmt_mmm(rr['steps_per_s'], '{:.0f}'):27s} {us} "
                    f"{rr['wall_process_s'][0]:7.2f} {mb}  {status}")
            # logging overhead: paired runs, ratio of trial wall times within each pair
            pairs = [(off["trial_wall_s"], on["trial_wall_s"]) for off, on in zip(runs["off"], runs["on"])
                     if off["trial_wall_s"] and on["trial_wall_s"] and off["sim_time_s"] == on["sim_time_s"]]
            ratios = [b / a_ for a_, b in pairs]
            res["log_overhead"] = med_min_max([100 * (x - 1) for x in ratios])
            # logging must not change the physics (same summary with and without --log)
            s_off, s_on = runs["off"][0]["summary"], runs["on"][0]["summary"]
            keys = ("distance_m", "heading_change_deg", "duty_factor", "sim_time_s", "status")
            res["log_invariant"] = bool(s_off and s_on and all(s_off.get(k) == s_on.get(k) for k in keys))
            say(f"   {'':13s} logging overhead (per-pair wall on/off - 1): {fmt_mmm(res['log_overhead'], '{:+.1f}')} %;"
                f" summary identical with and without --log: {'yes' if res['log_invariant'] else 'NO'}")
            off = res["off"]
            say(f"   {'':13s} controller ({plugin}): {fmt_mmm(off['controller_us_per_tick'], '{:.1f}')} us per tick "
                f"inside Step(), {fmt_mmm(off['controller_share_pct'], '{:.2f}')} % of the trial; integrator "
                f"{fmt_mmm(off['integrator_steps_per_tick'], '{:.1f}')} steps and "
                f"{fmt_mmm(off['realizations_per_tick'], '{:.1f}')} realizations per tick")
            self.results["speed"][name] = res
            if a.smoke:
                for mode in ("off", "on"):
                    if res[mode]["statuses"] != ["ok"]:
                        self.problems.append(f"{name} log {mode}: status {res[mode]['statuses']}")
                    if not res[mode]["rtf"]:
                        self.problems.append(f"{name} log {mode}: no real-time factor")
                if not res["log_invariant"]:
                    self.problems.append(f"{name}: summary differs with --log")
                if a.smoke_one:
                    break
        if not self.results["speed"]:
            say("   no config could be run")
            self.problems.append("no speed row")
        self.controller_cost()

    def controller_cost(self):
        """The CPG plugin's cost against the prescribed plugin's in the same environment: time inside
        the controller's Step() per tick and its share of the trial (medians of the log-off runs);
        the extra = (cpg - prescribed) us per tick over the prescribed trial's us per tick."""
        sp = self.results["speed"]
        rows = []
        for pres, cpg in (("walking", "cpg-walking"), ("swimming", "cpg-swimming")):
            if pres not in sp or cpg not in sp:
                continue
            a_, b_ = sp[pres]["off"], sp[cpg]["off"]
            if not (a_["controller_us_per_tick"] and b_["controller_us_per_tick"] and a_["us_per_step"]):
                continue
            extra = 100 * (b_["controller_us_per_tick"][0] - a_["controller_us_per_tick"][0]) / a_["us_per_step"]
            rows.append({"prescribed": pres, "cpg": cpg, "prescribed_us": a_["controller_us_per_tick"][0],
                         "cpg_us": b_["controller_us_per_tick"][0],
                         "prescribed_share_pct": a_["controller_share_pct"][0],
                         "cpg_share_pct": b_["controller_share_pct"][0], "extra_pct": extra})
        self.results["controller_cost"] = rows
        if rows:
            say("   controller cost, cpg vs prescribed (medians, log off; extra = the cpg's additional us per tick "
                "over the prescribed trial's us per tick; target <= 10 %):")
            for r in rows:
                say(f"   {r['cpg']:13s} {r['cpg_us']:.1f} us/tick ({r['cpg_share_pct']:.2f} % of its trial) vs "
                    f"{r['prescribed']} {r['prescribed_us']:.1f} us/tick ({r['prescribed_share_pct']:.2f} %): "
                    f"extra {r['extra_pct']:+.2f} % {'ok' if r['extra_pct'] <= 10 else 'NO'}")

    # ---------------------------------------------------------------------- log reading
    def pylog(self):
        if self._pylog is None:
            self._pylog = False
            for d in (os.path.join(self.build, "lcmtypes", "python"), os.path.join(ROOT, "build", "lcmtypes", "python")):
                if os.path.isdir(os.path.join(d, "salamander")):
                    sys.path.insert(0, d)
                    try:
                        import salamander.log  # noqa: F401
                        self._pylog = sys.modules["salamander.log"]
                        self.pylog_dir = d
                    except Exception as e:  # numpy missing, stale package ...
                        self.pylog_error = f"{d}: {e}"
                        sys.path.pop(0)
                        continue
                    break
            else:
                self.pylog_error = getattr(self, "pylog_error", "no salamander Python package in "
                                           f"{self.build}/lcmtypes/python (target salamander_lcmtypes_python)")
        return self._pylog

    def log_facts(self, path):
        """Trajectory facts of a log: time, COM (x, y), heading (rad) per sample, cycle period."""
        L = self.pylog()
        if not L:
            return None
        log = L.read(path)
        import numpy as np
        t = np.asarray(log.time_s, dtype=float)
        com = np.asarray(log.com_m, dtype=float)
        hd = np.asarray(log.heading_rad, dtype=float)
        period = None
        if "frequency_Hz" in list(log.controller_names):
            f = np.asarray(log.controller("frequency_Hz"), dtype=float)
            f = f[np.isfinite(f)]
            if f.size and f[-1] > 0:
                period = 1.0 / float(f[-1])
        if period is None:
            m = re.search(r"cycle_period_s:\s*([-+0-9.eE]+)", log.config_text or "")
            period = float(m.group(1)) if m and float(m.group(1)) > 0 else None
        return {"t": t.tolist(), "x": com[:, 0].tolist(), "y": com[:, 1].tolist(), "heading": hd.tolist(),
                "period_s": period, "n": int(t.size), "t_end": float(t[-1]),
                "com_end": com[-1].tolist()}

    @staticmethod
    def at(tr, key, t):
        """Linear interpolation of a log trajectory at time t."""
        ts, v = tr["t"], tr[key]
        if t <= ts[0]:
            return v[0]
        for i in range(1, len(ts)):
            if ts[i] >= t:
                w = (t - ts[i - 1]) / (ts[i] - ts[i - 1]) if ts[i] > ts[i - 1] else 1.0
                return v[i - 1] + w * (v[i] - v[i - 1])
        return v[-1]

    @staticmethod
    def path_length(tr, t_c):
        d = 0.0
        for i in range(1, len(tr["t"])):
            if tr["t"][i] > t_c + 1e-9:
                break
            d += math.hypot(tr["x"][i] - tr["x"][i - 1], tr["y"][i] - tr["y"][i - 1])
        return d

    # ----------------------------------------------------------------------------- guard
    def ref_cache_key(self, name, duration, sets, model=None):
        files = [self.config_path(name), model or self.model_file or
                 os.path.join(ROOT, "config", "model", "salamander.yaml")]
        # contents only (the snapshot's path changes from run to run)
        h = hashlib.sha256()
        for f in files:
            try:
                with open(f, "rb") as fh:
                    h.update(hashlib.sha256(fh.read()).digest())
            except OSError:
                h.update(b"<missing>")
        h.update(self.binaries_hash().encode())
        h.update(json.dumps([BENCH_VERSION, name, duration, list(sets)]).encode())
        return h.hexdigest()

    def facts_of_run(self, r, log):
        s = r.get("summary") or {}
        f = {"status": r.get("status", "?"), "sim_time_s": r.get("sim_time_s"), "distance_m": s.get("distance_m"),
             "duty_factor": s.get("duty_factor"), "heading_change_deg": s.get("heading_change_deg"),
             "rtf": r.get("rtf"), "trial_wall_s": r.get("trial_wall_s"), "log": None}
        if log and os.path.exists(log):
            try:
                f["log"] = self.log_facts(log)
            except Exception as e:  # a truncated log, a reader mismatch
                f["log_error"] = str(e)
        return f

    def reference(self, name, duration, ref, model=None):
        sets = [kv if "." in kv.split("=")[0] else "simulation." + kv for kv in ref.split(",")]
        cache_dir = os.path.join(self.build, "bench-cache")
        key = self.ref_cache_key(name, duration, sets, model)
        cpath = os.path.join(cache_dir, f"ref-{name}-{key[:32]}.json")
        if not self.a.no_cache and os.path.exists(cpath):
            with open(cpath) as fh:
                f = json.load(fh)
            if f.get("log") or not self.pylog():
                f["cached"] = True
                return f
        log = os.path.join(self.work, "ref.lcmlog")
        r = self.run_sim(name, duration, log=log, sets=sets, model=model)
        f = self.facts_of_run(r, log)
        f["sets"] = sets
        if os.path.exists(log):
            os.remove(log)
        if r["summary"] is not None:
            os.makedirs(cache_dir, exist_ok=True)
            with open(cpath, "w") as fh:
                json.dump(f, fh)
        f["cached"] = False
        return f

    @staticmethod
    def duty_diff(d1, d2):
        if not d1 or not d2:
            return None
        try:
            v = [abs(float(d1[k]) - float(d2[k])) for k in LIMBS]
        except (KeyError, TypeError, ValueError):
            return None
        return 100 * max(v)

    def section_guard(self):
        a = self.a
        refs = a.ref or DEFAULT_REFS
        dur = a.guard_duration or a.duration
        say(f"\n== 4. accuracy guard: the default physics vs converged references of the same trial "
            f"({', '.join(refs)}; the first is the primary), {dur:g} s (longer when a gait cycle needs it), "
            f"trajectories from the telemetry logs")
        if not self.pylog():
            say(f"   (no log reader: {self.pylog_error}; only the summary figures are compared)")
        say("   compared at t_c = the earliest end of the runs (= the trial's end unless one stops early):")
        say("   dCOM  = |COM (x, y) at t_c - the primary's| / the primary's distance travelled to t_c "
            "(= its distance_m)  (goal <= 2 %)")
        say("   dduty = max over limbs |duty factor - the primary's|, in points (ground only)  (goal <= 2)")
        say("   dhead = heading_change_deg (direction of travel over the last cycle) - the references' mean, vs "
            f"their scatter (max - min)  (goal |dhead| <= max(scatter, {HEAD_FLOOR_DEG:g} deg))")
        say("   refs  = the same figure for the other references against the primary (their own scatter)")
        if dur != a.duration:
            say(f"   (guard duration {dur:g} s differs from the timed {a.duration:g} s: the default runs are repeated)")
        for name in list(self.results["speed"]):
            t0 = time.perf_counter()
            dur = a.guard_duration or a.duration
            default = None
            if dur == a.duration and name in self.logs:
                default = self.facts_of_run(self.default_runs[name], self.logs[name])
                # the gait metrics need one full cycle after their window start max(1 s, 2 T)
                # (docs/metrics.md): a slow gait gets a longer guard trial
                T = default["log"]["period_s"] if default.get("log") else None
                need = max(1.0, 2 * T) + T if T else 3.0
                if not a.guard_duration and dur + 1e-9 < need:
                    dur = math.ceil(need * 10 - 1e-6) / 10
                    say(f"   {name:13s} cycle {T:.3g} s: the metrics window needs {need:g} s; guard trials of "
                        f"{dur:g} s (the default run is repeated)")
                    default = None
            if default is None:
                log = os.path.join(self.work, "default.lcmlog")
                default = self.facts_of_run(self.run_sim(name, dur, log=log), log)
            rs = []
            for ref in refs:
                f = self.reference(name, dur, ref)
                f["ref"] = ref
                rs.append(f)
                wall = f" ({f['trial_wall_s']:.0f} s wall)" if f.get("trial_wall_s") else ""
                say(f"   {name:13s} ref {ref:30s} {f['status']:8s} t_end {f['sim_time_s']:.3f} s{wall}"
                    f"{' (cached)' if f.get('cached') else ''}")
            g = self.guard_numbers(default, rs)
            g["duration_s"] = dur
            g["default"] = {k: v for k, v in default.items() if k != "log"}
            g["refs"] = [{k: v for k, v in r.items() if k != "log"} for r in rs]
            self.results["guard"][name] = g
            say(f"   {name:13s} {self.guard_text(g)}  [{time.perf_counter() - t0:.0f} s]")

    def guard_numbers(self, d, rs):
        p = rs[0]
        g = {"notes": []}
        if d["status"] != "ok":
            g["notes"].append(f"default {d['status']} at t={d['sim_time_s']:.3f} s")
        for r in rs:
            if r["status"] != "ok":
                g["notes"].append(f"ref {r['ref']} {r['status']} at t={r['sim_time_s']:.3f} s")
        g["distance_m"] = p.get("distance_m")
        g["dduty_pts"] = self.duty_diff(d.get("duty_factor"), p.get("duty_factor"))
        dd = [self.duty_diff(r.get("duty_factor"), p.get("duty_factor")) for r in rs[1:]]
        g["dduty_ref_scatter_pts"] = max(dd) if dd and all(x is not None for x in dd) else None
        g.update(dcom_pct=None, dcom_ref_scatter_pct=None, t_c=None, path_m=None, head_default_deg=None,
                 head_ref_mean_deg=None, head_ref_scatter_deg=None, dhead_deg=None, period_s=None)
        trs = [r.get("log") for r in rs]
        ends = [d["sim_time_s"]] + [r["sim_time_s"] for r in rs]
        same_end = all(e is not None and abs(e - ends[0]) < 1e-9 for e in ends)
        if d.get("log") and all(trs):
            t_c = min([d["log"]["t_end"]] + [tr["t_end"] for tr in trs])
            g["t_c"] = t_c

            def end(tr):
                return self.at(tr, "x", t_c), self.at(tr, "y", t_c)

            pe = end(trs[0])
            # distance travelled: the primary's horizontal COM displacement from the first
            # sample to t_c (= its distance_m when t_c is the trial's end)
            dist = math.hypot(pe[0] - trs[0]["x"][0], pe[1] - trs[0]["y"][0])
            g["path_m"] = dist
            if dist > 0:
                de = end(d["log"])
                g["dcom_pct"] = 100 * math.hypot(de[0] - pe[0], de[1] - pe[1]) / dist
                g["dcom_ref_scatter_pct"] = max((100 * math.hypot(end(tr)[0] - pe[0], end(tr)[1] - pe[1]) / dist
                                                 for tr in trs[1:]), default=None)
            g["period_s"] = d["log"]["period_s"] or trs[0]["period_s"]
            if not same_end:
                g["notes"].append(f"compared at t_c = {t_c:.3f} s (a run ended early)")
        # heading: heading_change_deg of the summaries (direction of the COM displacement over
        # the last full cycle, docs/metrics.md); comparable only when the runs end together
        hl = [r.get("heading_change_deg") for r in rs]
        hd = d.get("heading_change_deg")
        if same_end and hd is not None and all(h is not None for h in hl):
            g["head_default_deg"] = hd
            g["head_ref_mean_deg"] = statistics.mean(hl)
            g["head_ref_scatter_deg"] = max(hl) - min(hl)
            g["dhead_deg"] = hd - g["head_ref_mean_deg"]
        elif not same_end:
            g["notes"].append("runs end at different times: heading and duty factors not comparable")
            g["dduty_pts"] = g["dduty_ref_scatter_pts"] = None

        def verdict(x, goal):
            return None if x is None else x <= goal
        g["ok"] = {"dcom": verdict(g["dcom_pct"], 2.0), "dduty": verdict(g["dduty_pts"], 2.0),
                   "dhead": None if g["dhead_deg"] is None else
                   abs(g["dhead_deg"]) <= max(g["head_ref_scatter_deg"], HEAD_FLOOR_DEG)}
        return g

    @staticmethod
    def guard_text(g, short=False):
        def v(x, f):
            return "n/a" if x is None else f.format(x)

        def ok(k):
            return {None: "", True: " ok", False: " NO"}[g["ok"][k]]
        if short:
            return (f"dCOM {v(g['dcom_pct'], '{:.1f}')} %{ok('dcom')} | dduty {v(g['dduty_pts'], '{:.1f}')} pts"
                    f"{ok('dduty')} | dhead {v(g['dhead_deg'], '{:+.2f}')} deg vs scatter "
                    f"{v(g['head_ref_scatter_deg'], '{:.2f}')}{ok('dhead')}"
                    + (" | " + g["notes"][0] if g["notes"] else ""))
        s = (f"dCOM {v(g['dcom_pct'], '{:.2f}')} %{ok('dcom')} (refs {v(g['dcom_ref_scatter_pct'], '{:.2f}')} %; "
             f"distance {v(g['path_m'], '{:.4f}')} m to t_c {v(g['t_c'], '{:.3f}')} s); "
             f"dduty {v(g['dduty_pts'], '{:.1f}')} pts{ok('dduty')} (refs {v(g['dduty_ref_scatter_pts'], '{:.1f}')}); "
             f"dhead {v(g['dhead_deg'], '{:+.2f}')} deg{ok('dhead')} (default {v(g['head_default_deg'], '{:.2f}')}, refs "
             f"{v(g['head_ref_mean_deg'], '{:.2f}')}, scatter {v(g['head_ref_scatter_deg'], '{:.2f}')} deg; cycle "
             f"{v(g['period_s'], '{:.3g}')} s)")
        if g["notes"]:
            s += "; " + "; ".join(g["notes"])
        return s

    # -------------------------------------------------------------------------- settings
    def model_variant(self, overrides):
        """A copy of the model snapshot with keys of its ground: section replaced or added."""
        if not overrides:
            return self.model_file
        src = self.model_file or os.path.join(ROOT, "config", "model", "salamander.yaml")
        with open(src) as fh:
            text = fh.read()
        for k, v in overrides.items():
            new, n = re.subn(r"(\n  %s:\s*)[^\n#]+" % re.escape(k), r"\g<1>%s " % v, text)
            if n == 0:
                new, n = re.subn(r"(\nground:\n)", r"\g<1>  %s: %s\n" % (k, v), text)
            if n != 1:
                raise RuntimeError(f"model variant: cannot set ground.{k} in {src}")
            text = new
        tag = hashlib.sha256(json.dumps(overrides, sort_keys=True).encode()).hexdigest()[:12]
        path = os.path.join(self.inputs, f"model-{tag}.yaml")
        with open(path, "w") as fh:
            fh.write(text)
        return path

    def section_settings(self):
        """Explored physics/integrator settings: speed (median of --runs, log on) beside the
        guard against the default physics' converged references and against the setting's own
        converged run."""
        a = self.a
        refs = a.ref or DEFAULT_REFS
        dur = a.guard_duration or a.duration
        say(f"\n== 5. explored settings: {a.duration:g} s trials, {a.runs} run(s) each, log on; guard vs the "
            f"default physics' references ({', '.join(refs)}) and vs the setting's own converged run "
            f"(goals as in section 4)")
        out = {}
        for name in SETTINGS_CONFIGS:
            if not os.path.exists(self.config_path(name)):
                say(f"   {name}: missing config -- skipped")
                continue
            base = []
            for ref in refs:
                f = self.reference(name, dur, ref)
                f["ref"] = ref
                base.append(f)
            for label, model_over, sets, own in SETTINGS:
                model = self.model_variant(model_over)
                runs, first = [], None
                for i in range(a.runs):
                    log = os.path.join(self.work, "setting.lcmlog")
                    r = self.run_sim(name, a.duration, log=log if i == 0 else None, sets=sets, model=model)
                    runs.append(r)
                    if i == 0:
                        first = self.facts_of_run(r, log)
                        if os.path.exists(log):
                            os.remove(log)
                rtf = med_min_max([r["rtf"] for r in runs if r["rtf"]])
                g_found = self.guard_numbers(first, base) if a.duration == dur else None
                own_ref = self.reference(name, dur, ",".join(own), model=model)
                own_ref["ref"] = ",".join(own)
                g_own = self.guard_numbers(first, [own_ref]) if a.duration == dur else None
                row = {"config": name, "setting": label, "model": model_over, "sets": sets, "rtf": rtf,
                       "status": first["status"], "guard_default_physics": g_found, "guard_own": g_own,
                       "own_reference": own}
                out.setdefault(name, []).append(row)
                gt = self.guard_text(g_found, short=True) if g_found else "n/a"
                go = (f"dCOM {g_own['dcom_pct']:.1f} %{' ok' if g_own['ok']['dcom'] else ' NO'} | dduty "
                      f"{g_own['dduty_pts']:.1f} pts{' ok' if g_own['ok']['dduty'] else ' NO'}"
                      if g_own and g_own["dcom_pct"] is not None and g_own["dduty_pts"] is not None else "n/a")
                say(f"   {name:9s} {label:30s} RTF {fmt_mmm(rtf, '{:.2f}'):24s} {first['status']:8s}")
                say(f"   {'':9s} {'':30s} vs default physics: {gt}")
                say(f"   {'':9s} {'':30s} vs its own converged run: {go}")
        self.results["explored_settings"] = out

    # --------------------------------------------------------------------------- profile
    def section_profile(self):
        a = self.a
        name = next((n for n in ("walking", "cpg-walking") if os.path.exists(self.config_path(n))), None)
        say(f"\n== 2. time split: callgrind instruction counts (Ir) of a {a.profile_duration:g} s trial, "
            f"--log on (telemetry at the default rate)")
        if not name:
            say("   missing config: config/trials/walking.yaml and cpg-walking.yaml -- skipped")
            return
        if not shutil.which("valgrind") or not shutil.which("callgrind_annotate"):
            say("   valgrind/callgrind_annotate not installed -- skipped")
            return
        out = os.path.join(self.work, "callgrind.out")
        log = os.path.join(self.work, "profile.lcmlog")
        cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", self.sim, "--config",
               self.config_path(name)] + self.model_args() + ["--duration", f"{a.profile_duration:g}", "--quiet", "--summary-json",
               os.path.join(self.work, "profile.json"), "--log", log]
        t0 = time.perf_counter()
        p = subprocess.run(self.pin + cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0 or not os.path.exists(out):
            say(f"   callgrind run failed (exit {p.returncode}): {p.stderr.strip().splitlines()[-1:]}")
            return
        ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--tree=both", "--threshold=100", out],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        prof = parse_callgrind_tree(ann.stdout)
        with open(os.path.join(self.work, "profile.json")) as fh:
            sim_t = json.load(fh).get("sim_time_s", a.profile_duration)
        dt = self.results["settings"].get(name, {}).get("control_step_s", 1e-3)
        ticks = max(1, round(sim_t / dt))
        split = split_costs(prof)
        split.update({"config": name, "sim_time_s": sim_t, "ticks": ticks, "valgrind_wall_s": wall})
        self.results["profile"] = split
        total = split["total"]
        loop = split["trial_loop"]
        say(f"   config {name}, simulated {sim_t:g} s = {ticks} control ticks, valgrind wall {wall:.0f} s; "
            f"callgrind_annotate --inclusive=yes --tree=both")
        say(f"   {'part':44s} {'Ir':>16s} {'% total':>8s} {'% loop':>7s} {'Ir/tick':>12s}   functions (inclusive)")
        for key, label, what in SPLIT_ROWS:
            v = split[key]
            pl = f"{100 * v / loop:6.2f}%" if loop and key != "other" else f"{'':7s}"
            say(f"   {label:44s} {fmt_int(v):>16s} {100 * v / total:7.2f}% {pl} "
                f"{fmt_int(v / ticks):>12s}   {what}")
        say(f"   {'total (PROGRAM TOTALS)':44s} {fmt_int(total):>16s}  100.00%")
        say(f"   {'  of which the trial loop (RunTrial)':44s} {fmt_int(loop):>16s} {100 * loop / total:7.2f}%")
        if split["unmatched"]:
            say("   not found in the profile (inlined or renamed?): " + ", ".join(split["unmatched"]))

    # ----------------------------------------------------------------------------- peers
    def venv_python(self):
        return os.path.join(self.a.venv, "bin", "python")

    def ensure_venv(self):
        py = self.venv_python()
        ok = os.path.exists(py) and subprocess.run([py, "-c", "import mujoco, numpy"],
                                                    capture_output=True).returncode == 0
        if ok:
            return True, None
        if self.a.no_pip:
            return False, f"no venv with mujoco at {self.a.venv} and --no-pip given"
        base = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
        say(f"   creating {self.a.venv} from {base}; pip install mujoco=={MUJOCO_VERSION} numpy")
        if not os.path.exists(py):
            r = subprocess.run([base, "-m", "venv", self.a.venv], capture_output=True, text=True)
            if r.returncode:
                return False, "venv creation failed: " + r.stderr.strip()[-300:]
        pip = [py, "-m", "pip", "install", "-q", "--disable-pip-version-check"]
        r = subprocess.run(pip + [f"mujoco=={MUJOCO_VERSION}", "numpy"], capture_output=True, text=True)
        if r.returncode:
            say(f"   pip refused mujoco=={MUJOCO_VERSION}: {r.stderr.strip().splitlines()[-1:]}; trying the latest once")
            r = subprocess.run(pip + ["mujoco", "numpy"], capture_output=True, text=True)
            if r.returncode:
                return False, "pip install mujoco failed: " + r.stderr.strip()[-300:]
        return True, None

    def ours_for_peers(self):
        """Our walking row (log off): prescribed walking, else cpg-walking, else trotting; a
        trial that stopped early is used only when none ran through."""
        rows = [(n, self.results["speed"].get(n)) for n in ("walking", "cpg-walking", "trotting")]
        rows = [(n, r) for n, r in rows if r and r["off"]["steps_per_s"]]
        for n, r in sorted(rows, key=lambda nr: nr[1]["off"]["statuses"] != ["ok"]):
            note = "" if r["off"]["statuses"] == ["ok"] else \
                f" (status {','.join(r['off']['statuses'])} at t={r['off']['sim_time_s'][0]:.3f} s: timed up to there)"
            return n, r["off"]["steps_per_s"][0], note
        return None, None, ""

    def section_peers(self):
        a = self.a
        say(f"\n== 3. side by side: the same body in MuJoCo (bench/peers/), {a.peer_seconds:g} s of model time, "
            f"dt 1 ms, {a.peer_runs} timed runs after one warm-up, {self.pin_note}")
        ok, why = self.ensure_venv()
        if not ok:
            say(f"   MuJoCo rows skipped: {why}")
            return
        py = self.venv_python()
        wd = os.path.join(self.work, "peers")
        os.makedirs(wd, exist_ok=True)
        for f in glob.glob(os.path.join(HERE, "peers", "*")):
            if os.path.isfile(f):
                shutil.copy(f, wd)
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
        env.pop("TABLE2", None)
        mjver = subprocess.run([py, "-c", "import mujoco; print(mujoco.__version__)"], capture_output=True,
                               text=True).stdout.strip()
        # the C loop (testspeed-like) against the wheel's libmujoco, when gcc is there
        tsp = None
        if shutil.which("gcc"):
            mjdir = subprocess.run([py, "-c", "import mujoco, os; print(os.path.dirname(mujoco.__file__))"],
                                   capture_output=True, text=True).stdout.strip()
            libs = sorted(glob.glob(os.path.join(mjdir, "libmujoco.so*")))
            if libs:
                tsp = os.path.join(wd, "testspeed_sal")
                r = subprocess.run(["gcc", "-O2", "-o", tsp, os.path.join(wd, "testspeed_sal.c"), f"-I{mjdir}/include",
                                    libs[0], f"-Wl,-rpath,{mjdir}", "-lm"], capture_output=True, text=True)
                if r.returncode:
                    say(f"   testspeed_sal build failed: {r.stderr.strip()[-200:]}")
                    tsp = None
        ours_name, ours, ours_note = self.ours_for_peers()
        peers = {"mujoco_version": mjver, "ours_config": ours_name, "ours_steps_per_s": ours, "rows": []}
        nstep = int(round(a.peer_seconds / 1e-3))
        for table2 in (False, True):
            tag = "table2" if table2 else "original"
            xml = os.path.join(wd, f"salamander_{tag}.xml")
            gait = os.path.join(wd, f"gait_{tag}.txt")
            jout = os.path.join(wd, f"mujoco_{tag}.json")
            gen = [py, "salamander_model.py"] + (["--table2"] if table2 else []) + [xml]
            subprocess.run(gen, cwd=wd, env=env, check=True, capture_output=True)
            cmd = self.pin + [py, "bench_mujoco.py", "--xml", xml, "--gait-out", gait, "--nrep", str(a.peer_runs),
                              "--seconds", f"{a.peer_seconds:g}", "--json-out", jout] + (["--table2"] if table2 else [])
            r = subprocess.run(cmd, cwd=wd, env=env, capture_output=True, text=True)
            if r.returncode:
                say(f"   MuJoCo ({tag}) failed: {r.stderr.strip()[-300:]}")
                continue
            with open(jout) as fh:
                j = json.load(fh)
            san = j["sanity"]
            label = "Table 2 joint constants" if table2 else "original joint constants"
            for key, desc in (("rollout", "mujoco.rollout (C++ loop, 1 thread)"),
                              ("py_numpy", "Python loop (numpy ctrl + mj_step)")):
                x = j["results"][key]
                peers["rows"].append({"constants": tag, "path": desc, "steps_per_s": (x["steps_per_s_median"],
                                     x["steps_per_s_min"], x["steps_per_s_max"]), "mean_ncon": san["mean_ncon"],
                                      "root_dx_m": san["root_displacement_m"][0]})
            if tsp:
                c = subprocess.run(self.pin + [tsp, xml, gait, str(nstep), str(a.peer_runs)], capture_output=True, text=True)
                m = re.search(r"median=(\d+) min=(\d+) max=(\d+)", c.stdout)
                if m:
                    peers["rows"].append({"constants": tag, "path": "C loop (testspeed_sal.c, mj_step)",
                                          "steps_per_s": tuple(float(g) for g in m.groups()),
                                          "mean_ncon": san["mean_ncon"], "root_dx_m": san["root_displacement_m"][0]})
            say(f"   {label}: MuJoCo sanity: root dx {san['root_displacement_m'][0]:+.4f} m, "
                f"mean contacts {san['mean_ncon']:.2f}, final root z {san['final_root_z'] * 1e3:.1f} mm")
        say(f"   MuJoCo {mjver} (venv {a.venv}); ours: {ours_name or 'n/a'} log off, "
            f"{fmt_int(ours) if ours else 'n/a'} steps/s median (section 1, this run){ours_note}")
        say(f"   {'constants':9s} {'MuJoCo path':38s} {'steps/s median [min .. max]':32s} {'us/step':>8s} {'ours/MuJoCo':>12s}")
        for row in peers["rows"]:
            s = row["steps_per_s"]
            ratio = ours / s[0] if ours else None
            row["ratio"] = ratio
            say(f"   {row['constants']:9s} {row['path']:38s} {fmt_mmm(s, '{:.0f}'):32s} {1e6 / s[0]:8.1f} "
                f"{('%.4f' % ratio) if ratio else 'n/a':>12s}")
        # ODE: libode-dev (installed by scripts/setup.sh; the rows are skipped, and say so, without it)
        if os.path.exists("/usr/include/ode/ode.h") and shutil.which("gcc"):
            r = subprocess.run([py, "export_model.py", os.path.join(wd, "salamander_original.xml")], cwd=wd, env=env,
                               capture_output=True, text=True)
            b = subprocess.run(["gcc", "-O2", "-o", "ode_sal", "ode_sal.c", "-lode", "-lm"], cwd=wd,
                               capture_output=True, text=True)
            if r.returncode == 0 and b.returncode == 0:
                for mode, extra in (("quick", ["20"]), ("world", [])):
                    c = subprocess.run(self.pin + ["./ode_sal", "salamander_ode.txt", mode, str(nstep), str(a.peer_runs)]
                                       + extra, cwd=wd, capture_output=True, text=True)
                    m = re.search(r"median=(\d+) min=(\d+) max=(\d+)", c.stdout)
                    if m:
                        s = tuple(float(g) for g in m.groups())
                        say(f"   {'original':9s} {'ODE dWorld' + ('QuickStep 20 it' if mode == 'quick' else 'Step'):38s} "
                            f"{fmt_mmm(s, '{:.0f}'):32s} {1e6 / s[0]:8.1f} {('%.4f' % (ours / s[0])) if ours else 'n/a':>12s}")
                        peers["rows"].append({"constants": "original", "path": "ODE " + mode, "steps_per_s": s})
            else:
                say("   ODE rows: build failed")
        else:
            say("   ODE rows skipped: libode-dev is not installed (bash scripts/setup.sh installs it)")
        self.results["peers"] = peers

    # --------------------------------------------------------------------------- summary
    def section_summary(self):
        sp = self.results["speed"]
        if not sp:
            return
        say("\n== summary: speed (medians) beside accuracy (default physics vs converged reference)")
        say(f"   {'config':13s} {'log':3s} {'RTF':>6s} {'steps/s':>8s} {'us/step':>8s}   accuracy guard")
        for name, r in sp.items():
            g = self.results["guard"].get(name)
            for mode in ("off", "on"):
                x = r[mode]
                rtf = f"{x['rtf'][0]:6.3f}" if x["rtf"] else f"{'n/a':>6s}"
                sps = f"{x['steps_per_s'][0]:8.0f}" if x["steps_per_s"] else f"{'n/a':>8s}"
                us = f"{x['us_per_step']:8.0f}" if x["us_per_step"] else f"{'n/a':>8s}"
                if g is None:
                    gt = "not run" if mode == "off" else ""
                else:
                    gt = self.guard_text(g, short=True) if mode == "off" else "(same physics as log off)" \
                        if r["log_invariant"] else "(summary differs from log off!)"
                say(f"   {name:13s} {mode:3s} {rtf} {sps} {us}   {gt}")


SPLIT_ROWS = [
    ("mechanics", "mechanics (Simbody: realize*, integrator)", "Simulation::Step - ModelForces::calcForce - step bookkeeping"),
    ("gravity", "  of which Simbody gravity force", "Force::GravityImpl::calcForce"),
    ("contact", "contact (ground)", "Impl::ContactForce + applyForceToBodyPoint/findStationAtGroundPoint, from calcForce"),
    ("muscles", "muscles + joint stops", "calcForce - contact - water (MuscleTorque/StopTorque inlined there)"),
    ("water", "water", "Impl::WaterForce + applyForceToBodyPoint, from calcForce"),
    ("bookkeeping", "step bookkeeping", "MusclePower, CheckHealth, Heading (in Simulation::Step)"),
    ("controller", "controller", "PluginController::Step (the plugin's step)"),
    ("sensors", "sensors (every tick)", "Simulation::CurrentSensors"),
    ("recording", "recording samples (every telemetry period)", "CurrentSample from RunTrial + PluginController::Telemetry"),
    ("telemetry", "telemetry (LCM log writing)", "TelemetryWriter::* / TelemetryObserver::* (top-level calls)"),
    ("other", "other (startup, config, metrics, exit)", "total - the rows above"),
]


def parse_callgrind_tree(text):
    """callgrind_annotate --inclusive=yes --tree=both output -> {"total", "incl": {fn: Ir},
    "callers": {fn: {caller: Ir}}, "callees": {fn: {callee: Ir}}} (function names without
    file and object)."""
    line_re = re.compile(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+([<>*])\s+(.*)$")
    total = 0
    incl, callers, callees = {}, {}, {}
    block = []

    def name_of(rest):
        rest = rest.strip()
        if rest.endswith("]") and " [" in rest:
            rest = rest[:rest.rindex(" [")]
        rest = re.sub(r" \([\d,]+x\)$", "", rest)
        m = re.match(r"^([^:]*):(?!:)(.*)$", rest)   # "file:function"; the file has no colon
        return m.group(2) if m else rest

    def flush():
        star = next((b for b in block if b[1] == "*"), None)
        if star:
            fn = star[2]
            incl[fn] = incl.get(fn, 0) + star[0]
            for cost, kind, other in block:
                if kind == "<":
                    callers.setdefault(fn, {})
                    callers[fn][other] = callers[fn].get(other, 0) + cost
                elif kind == ">":
                    callees.setdefault(fn, {})
                    callees[fn][other] = callees[fn].get(other, 0) + cost
        block.clear()

    for ln in text.splitlines():
        m = re.match(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+PROGRAM TOTALS", ln)
        if m:
            total = int(m.group(1).replace(",", ""))
            continue
        m = line_re.match(ln)
        if m:
            block.append((int(m.group(1).replace(",", "")), m.group(2), name_of(m.group(3))))
        elif not ln.strip():
            flush()
    flush()
    return {"total": total, "incl": incl, "callers": callers, "callees": callees}


def split_costs(prof):
    incl, callers, callees = prof["incl"], prof["callers"], prof["callees"]
    unmatched = []

    def fns(pat):
        r = re.compile(pat)
        return [f for f in incl if r.search(f)]

    def inc(pat, note=True):
        fs = fns(pat)
        if not fs and note:
            unmatched.append(pat)
        return sum(incl[f] for f in fs)

    def edges(callee_pat, caller_pat=None, caller_not=None):
        """Ir of calls into functions matching callee_pat from callers matching caller_pat
        (and not matching caller_not)."""
        tot = 0
        for f in fns(callee_pat):
            for c, v in callers.get(f, {}).items():
                if caller_pat and not re.search(caller_pat, c):
                    continue
                if caller_not and re.search(caller_not, c):
                    continue
                tot += v
        return tot

    def callee_cost(caller_pat, callee_pat):
        tot = 0
        for f in fns(caller_pat):
            for c, v in callees.get(f, {}).items():
                if re.search(callee_pat, c):
                    tot += v
        return tot

    total = prof["total"] or max(incl.values(), default=0)
    loop = inc(r"^salamander::RunTrial\(")
    step = inc(r"^salamander::Simulation::Step\(\)")
    cf_pat = r"^salamander::ModelForces::calcForce\("
    forces = inc(cf_pat)
    water_env = callee_cost(cf_pat, r"Impl::WaterForce\(") > 0
    contact = callee_cost(cf_pat, r"Impl::ContactForce\(")
    water = callee_cost(cf_pat, r"Impl::WaterForce\(")
    body_pt = callee_cost(cf_pat, r"MobilizedBody::applyForceToBodyPoint\(|MobilizedBody::findStationAtGroundPoint\(|"
                                  r"MobilizedBody::getBodyMass\(|Gravity::getMagnitude\(")
    if water_env:
        water += body_pt
    else:
        contact += body_pt
    muscles = max(0, forces - contact - water)
    book = (edges(r"Impl::MusclePower\(", r"Simulation::Step\(") + edges(r"Impl::CheckHealth\(", r"Simulation::Step\(")
            + edges(r"Impl::Heading\(", r"Simulation::Step\("))
    gravity = inc(r"Force::GravityImpl::calcForce\(", note=False)
    mechanics = max(0, step - forces - book)
    controller = inc(r"^salamander::PluginController::Step\(")
    sensors = inc(r"^salamander::Simulation::CurrentSensors\(")
    recording = (edges(r"^salamander::Simulation::CurrentSample\(\)", caller_not=r"CurrentSensors")
                 + inc(r"^salamander::PluginController::Telemetry", note=False))
    tel_pat = r"salamander::TelemetryWriter::|TelemetryObserver::"
    telemetry = edges(tel_pat, caller_not=tel_pat)
    rows = {"mechanics": mechanics, "contact": contact, "muscles": muscles, "water": water, "bookkeeping": book,
            "controller": controller, "sensors": sensors, "recording": recording, "telemetry": telemetry}
    other = max(0, total - sum(rows.values()))
    rows.update({"other": other, "gravity": gravity, "total": total, "trial_loop": loop, "step": step,
                 "forces": forces, "setup_outside_loop": total - loop, "unmatched": unmatched})
    return rows


# ------------------------------------------------------------------------------------ main
def machine_line():
    model = ""
    try:
        with open("/proc/cpuinfo") as fh:
            m = re.search(r"model name\s*:\s*(.*)", fh.read())
            model = m.group(1).strip() if m else ""
    except OSError:
        pass
    la = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    return (f"{model or platform.processor()}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()}, "
            f"load average {la[0]:.2f} {la[1]:.2f} {la[2]:.2f}")


def git_line():
    try:
        head = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip().splitlines()
        return f"git {head or '?'}" + (f" + {len(dirty)} modified files" if dirty else "")
    except OSError:
        return "git ?"


def default_build_dir():
    env = os.environ.get("SALAMANDER_BUILD_DIR")
    if env:
        return env
    for d in ("build", "build-bench"):
        if os.path.exists(os.path.join(ROOT, d, "tools", "salamander-sim")):
            return os.path.join(ROOT, d)
    return os.path.join(ROOT, "build")


def main():
    ap = argparse.ArgumentParser(prog="bench/run.sh", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=None,
                    help="build tree with tools/salamander-sim and plugins-out/ (default: $SALAMANDER_BUILD_DIR, "
                         "else build/ or build-bench/, the first that has salamander-sim)")
    ap.add_argument("--runs", type=int, default=5, help="timed runs per setting (default 5)")
    ap.add_argument("--duration", type=float, default=5.0, help="simulated seconds per timed trial (default 5)")
    ap.add_argument("--quick", action="store_true", help="1 run of 1 s per setting (guard and MuJoCo shortened too)")
    ap.add_argument("--smoke", action="store_true",
                    help="0.2 s of one config, log off and on, no profiler/MuJoCo/references; checks the rows, "
                         "exits 1 if one is missing or a trial failed (the ctest 'bench')")
    ap.add_argument("--configs", default=None, help="comma-separated config names (default: " +
                    ",".join(c[0] for c in CONFIGS) + ")")
    ap.add_argument("--only", default=None, help="comma-separated sections: speed,profile,peers,guard,settings (default all)")
    ap.add_argument("--cpu", type=int, default=1, help="core for taskset -c (default 1; -1: no pinning)")
    ap.add_argument("--profile-duration", type=float, default=0.2, help="simulated seconds under callgrind (0.2)")
    ap.add_argument("--ref", action="append", default=None,
                    help="a reference setting for the guard, comma-separated KEY=VALUE under simulation. "
                         f"(repeatable; default {' '.join(DEFAULT_REFS)}; the first is the primary)")
    ap.add_argument("--guard-duration", type=float, default=None, help="simulated seconds of the guard (default: --duration)")
    ap.add_argument("--no-cache", action="store_true", help="recompute the guard references (cached in <build>/bench-cache)")
    ap.add_argument("--peer-runs", type=int, default=None, help="MuJoCo timed runs (default: max(5, --runs))")
    ap.add_argument("--peer-seconds", type=float, default=None, help="MuJoCo model seconds (default: --duration)")
    ap.add_argument("--venv", default=os.path.join(ROOT, "build", "bench-venv"),
                    help="venv for MuJoCo (default build/bench-venv; created from /usr/bin/python3 with pip)")
    ap.add_argument("--no-pip", action="store_true", help="never pip install (MuJoCo rows skipped without the venv)")
    ap.add_argument("--work", default=None, help="work directory (default: a temporary one, removed at the end)")
    ap.add_argument("--keep", action="store_true", help="keep the work directory")
    ap.add_argument("--json-out", default=None, help="write every figure as JSON")
    a = ap.parse_args()
    if a.quick:
        a.runs, a.duration = 1, 1.0
        a.guard_duration = a.guard_duration or 1.0   # no lengthening for slow gaits
    a.smoke_one = False
    if a.smoke:
        a.runs, a.duration = 1, 0.2
        a.only = a.only or "speed,guard-smoke"
        a.no_pip = True
        if not a.configs:
            a.configs = ",".join(n for n in ("walking", "cpg-walking")
                                 if os.path.exists(os.path.join(ROOT, "config", "trials", n + ".yaml")))
            a.smoke_one = True
    a.peer_runs = a.peer_runs or max(5, a.runs)
    a.peer_seconds = a.peer_seconds or a.duration
    a.build_dir = os.path.abspath(a.build_dir or default_build_dir())
    a.venv = os.path.abspath(a.venv)
    sections = (a.only or "speed,profile,peers,guard,settings").split(",")
    say(f"== libsalamander benchmark ({git_line()}), {time.strftime('%Y-%m-%d %H:%M:%S')}")
    say(f"   machine: {machine_line()}")
    sim = os.path.join(a.build_dir, "tools", "salamander-sim")
    if not os.path.exists(sim):
        say(f"   salamander-sim not found: {sim} (build the targets salamander-sim salamander_plugins, "
            f"or give --build-dir)")
        return 1
    b = Bench(a)
    say(f"   build: {a.build_dir}; {b.pin_note}; shared machine: other processes run beside this one, "
        f"so the figures are noisy (see the [min .. max] ranges)")
    b.snapshot_inputs()
    say(f"   inputs: config/trials/*.yaml and config/model/salamander.yaml copied at the start; every run reads "
        f"the copies")
    try:
        if "speed" in sections:
            b.section_speed()
            b.check_binaries("after the speed runs")
        if b.results["settings"]:
            st = next(iter(b.results["settings"].values()))
            say(f"   physics: integrator {st['integrator']}, accuracy {st['accuracy']:g}, max step "
                f"{st['max_step_s'] or st['control_step_s']:g} s, control step {st['control_step_s'] * 1e3:g} ms, "
                f"telemetry every {st['telemetry_period_s'] * 1e3:g} ms (config defaults)")
        if "guard-smoke" in sections:
            say("\n== log check (smoke): the log-on run's log read back with the Python package")
            for name, path in b.logs.items():
                if not b.pylog():
                    say(f"   {name:13s} log reader unavailable: {b.pylog_error}")
                    continue
                f = b.log_facts(path)
                say(f"   {name:13s} log samples {f['n']}, t_end {f['t_end']:.3f} s, COM end "
                    f"({f['com_end'][0]:.4f}, {f['com_end'][1]:.4f}) m (reader {b.pylog_dir})")
                if f["n"] < 2:
                    b.problems.append(f"{name}: log has {f['n']} samples")
        if "profile" in sections:
            b.section_profile()
            b.check_binaries("after the profile section")
        if "peers" in sections:
            b.section_peers()
            b.check_binaries("after the peers section")
        if "guard" in sections:
            b.section_guard()
            b.check_binaries("after the guard section")
        if "settings" in sections:
            b.section_settings()
            b.check_binaries("after the settings section")
        if "speed" in sections and not a.smoke:
            b.section_summary()
    finally:
        if a.json_out:
            with open(a.json_out, "w") as fh:
                json.dump(b.results, fh, indent=1, default=str)
            say(f"\n   figures written to {a.json_out}")
        if a.keep or a.work:
            say(f"   work directory kept: {b.work}")
        else:
            shutil.rmtree(b.work, ignore_errors=True)
    if a.smoke:
        if b.problems:
            say("smoke: FAILED: " + "; ".join(b.problems))
            return 1
        say("smoke: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
