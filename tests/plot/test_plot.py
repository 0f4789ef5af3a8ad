"""Tests of salamander-plot (docs/figures.md), run by ctest (tests/plot.cmake, label "figures").

  test_plot.py trial --plot PLOT --sim SIM --analyze ANALYZE --config NAME --duration S --work DIR
      Runs one trial to a log, draws every figure and checks the PNGs, the data files beside
      them, figures.json, that the footfall stance fractions are salamander-analyze's duty
      factors (and those the share of foot-down samples computed here from the log), that the
      footfall bars are the log's foot-down runs (whole log and a sub-window); checks the
      empty-window and wrong-prefix errors.
  test_plot.py synthetic --plot PLOT --analyze ANALYZE --work DIR
      Writes a log of known content (make_synthetic_log.py: every foot down 75 % of each 0.5 s
      cycle, the head travelling 0.1 m in a straight line), runs salamander-analyze --json and
      salamander-plot on it, and checks the numbers in the data they write.
  test_plot.py bad-input --plot PLOT --work DIR
      A missing log, a file that is not a salamander log, bad options and a failing
      salamander-analyze exit 1 with a message naming the file (or the option).

Needs numpy, the `lcm` wheel and the `salamander` package (PYTHONPATH) in this interpreter
(the venv of scripts/setup.sh). The plot tool itself is run with PYTHONPATH removed, so it must
find the package on its own.
"""
import argparse
import json
import math
import os
import shutil
import struct
import subprocess
import sys

import numpy as np

import salamander.log

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_synthetic_log as synthetic  # noqa: E402

FIGURES = ("stick", "footfall", "activation", "joints")
LIMBS = ("lf", "rf", "lh", "rh")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
TOL = 1e-12

failures = []


def check(cond, message):
    if cond:
        print("ok   " + message)
    else:
        print("FAIL " + message)
        failures.append(message)
    return cond


def tool_env(work):
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)  # the tool must find the package relative to itself
    env["MPLCONFIGDIR"] = os.path.join(work, "mplconfig")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def run(cmd, work, what):
    print("$ " + " ".join(cmd))
    p = subprocess.run(cmd, env=tool_env(work), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, check=False)
    if p.stdout.strip():
        print("  stdout: " + p.stdout.strip().replace("\n", "\n          "))
    if p.stderr.strip():
        print("  stderr: " + p.stderr.strip().replace("\n", "\n          "))
    print("  exit %d (%s)" % (p.returncode, what))
    return p


def png_info(path):
    """(width, height) of a PNG file, or raises ValueError saying what is wrong."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != PNG_MAGIC:
        raise ValueError("no PNG signature (first bytes %r)" % data[:8])
    length, kind = struct.unpack(">I4s", data[8:16])
    if kind != b"IHDR" or length != 13:
        raise ValueError("first chunk is %r, not IHDR" % kind)
    width, height = struct.unpack(">II", data[16:24])
    if data[-12:-4] != b"\x00\x00\x00\x00IEND":
        raise ValueError("does not end with an IEND chunk (truncated?)")
    return width, height


def check_png(path):
    name = os.path.basename(path)
    if not check(os.path.isfile(path), "%s exists" % name):
        return
    size = os.path.getsize(path)
    try:
        width, height = png_info(path)
    except ValueError as e:
        check(False, "%s is a valid PNG: %s" % (name, e))
        return
    check(True, "%s is a valid PNG (%d x %d px, %d bytes)" % (name, width, height, size))
    check(5_000 <= size <= 20_000_000, "%s size %d bytes is in 5 kB..20 MB" % (name, size))
    check(width >= 300 and height >= 150, "%s is at least 300 x 150 px" % name)


def independent_stance(foot_down, times, t_from, t_to):
    """Share of samples with from - 1e-9 <= t <= to + 1e-9 whose foot is down, per limb."""
    sel = [i for i, t in enumerate(times) if t_from - 1e-9 <= t <= t_to + 1e-9]
    out = {}
    for k, limb in enumerate(LIMBS):
        down = sum(1 for i in sel if bool(foot_down[i][k]))
        out[limb] = down / len(sel)
    return out, len(sel)


def compare_stance(got, want, label):
    for limb in LIMBS:
        g = got.get(limb) if isinstance(got, dict) else None
        ok = isinstance(g, float) or isinstance(g, int)
        check(ok and abs(g - want[limb]) <= TOL,
              "%s stance fraction %s = %r, independent %r (tolerance %g)"
              % (label, limb, g, want[limb], TOL))


GAIT_KEYS = ("stance_s", "swing_s", "stance_durations_s", "swing_durations_s",
             "stance_starts_s", "swing_starts_s")


def load_json(path, what):
    if not check(os.path.isfile(path), "%s exists (%s)" % (what, path)):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except ValueError as e:
        check(False, "%s is valid JSON: %s" % (what, e))
        return None


def check_data_files(out_dir, manifest):
    """Every figure listed in figures.json has NAME.json beside its PNG; returns {name: data}."""
    data = {}
    for entry in manifest.get("figures", []):
        name = entry.get("name")
        check(entry.get("data") == name + ".json", "%s: figures.json names its data file %r"
              % (name, entry.get("data")))
        d = load_json(os.path.join(out_dir, name + ".json"), "%s.json" % name)
        if d is not None:
            check(d.get("figure") == name and d.get("png") == name + ".png",
                  "%s.json belongs to %s.png" % (name, name))
            data[name] = d
    return data


def check_metrics_from_analyze(out_dir, manifest, footfall_data, reference, label):
    """The footfall numbers are salamander-analyze's: its JSON in DIR/analyze.json, equal to
    reference (an analyze run by this checker)."""
    plot_metrics = load_json(os.path.join(out_dir, "analyze.json"), label + " analyze.json")
    meta = manifest.get("metrics") or {}
    check(meta.get("source") == "salamander-analyze" and meta.get("file") == "analyze.json",
          "%s figures.json: metrics from salamander-analyze (%r)" % (label, meta))
    if plot_metrics is None:
        return
    keys = [k for k in reference if k != "real_time_factor"]
    check(all(plot_metrics.get(k) == reference[k] for k in keys),
          "%s DIR/analyze.json equals this checker's salamander-analyze run" % label)
    entry = figure_entry(manifest, "footfall") or {}
    duty = reference.get("duty_factor")
    want = {limb: (duty[limb] if duty else None) for limb in LIMBS}
    check(entry.get("stance_fraction") == want,
          "%s figures.json footfall stance_fraction %r = analyze duty_factor %r"
          % (label, entry.get("stance_fraction"), want))
    if footfall_data is None:
        return
    check(footfall_data.get("stance_fraction") == want,
          "%s footfall.json stance_fraction = analyze duty_factor" % label)
    check(footfall_data.get("support_fraction") == reference.get("support_fraction"),
          "%s footfall.json support_fraction = analyze's" % label)
    for key in GAIT_KEYS:
        check(footfall_data.get(key) == reference.get(key),
              "%s footfall.json %s = analyze's" % (label, key))
    mw = footfall_data.get("metrics_window") or {}
    check(mw.get("start_s") == reference.get("window_start_s")
          and mw.get("end_s") == reference.get("window_end_s"),
          "%s footfall.json metrics_window = analyze's [%r, %r)"
          % (label, reference.get("window_start_s"), reference.get("window_end_s")))


def check_bars(footfall_data, foot_down, times, t_from, t_to, label):
    """The drawn bars are exactly the runs of foot-down samples in the window."""
    bars = footfall_data.get("bars_s") or {}
    sel = [i for i, t in enumerate(times) if t_from - 1e-9 <= t <= t_to + 1e-9]
    for k, limb in enumerate(LIMBS):
        down = [times[i] for i in sel if foot_down[i][k]]
        covered = []
        for start, end in bars.get(limb, []):
            covered += [times[i] for i in sel if start - 1e-9 <= times[i] < end - 1e-9]
        check(covered == down,
              "%s %s: the %d bars cover exactly the %d foot-down samples"
              % (label, limb, len(bars.get(limb, [])), len(down)))


def load_manifest(out_dir):
    path = os.path.join(out_dir, "figures.json")
    if not check(os.path.isfile(path), "figures.json exists in %s" % out_dir):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def plot_every_figure(a, log_path, out, work, extra=()):
    """salamander-plot LOG --out OUT [extra]: exits 0, writes every figure's PNG; returns the
    figures.json manifest (None, a failure recorded, if any of that failed)."""
    p = run([a.plot, log_path, "--out", out] + list(extra), work, "salamander-plot")
    if not check(p.returncode == 0, "salamander-plot exits 0"):
        return None
    for name in FIGURES:
        check_png(os.path.join(out, name + ".png"))
    return load_manifest(out)


def figure_entry(manifest, name):
    for entry in manifest.get("figures", []):
        if entry.get("name") == name:
            return entry
    return None


def test_trial(a):
    work = a.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    log_path = os.path.join(work, "%s.lcmlog" % a.config)

    # 1. the log
    p = run([a.sim, "--config", a.config, "--duration", str(a.duration), "--log", log_path,
             "--quiet"], work, "salamander-sim")
    if not check(p.returncode in (0, 2), "salamander-sim exits 0 (ok) or 2 (diverged: the log "
                                         "still holds the trial up to that point)"):
        return
    if p.returncode == 2:
        print("note: the trial diverged; the figures cover the part before it stopped")
    if not check(os.path.isfile(log_path), "the log %s exists" % log_path):
        return
    log = salamander.log.read(log_path)
    n = len(log)
    if not check(n > 1, "the log has samples (%d)" % n):
        return
    times = [float(t) for t in log.time_s]
    foot_down = log.foot_down.tolist()

    # 2. every figure, whole log
    out = os.path.join(work, "all")
    manifest = plot_every_figure(a, log_path, out, work, ["--every", "0.1"])
    if manifest is None:
        return
    listed = [e.get("file") for e in manifest.get("figures", [])]
    check([e.get("name") for e in manifest["figures"]] == list(FIGURES),
          "figures.json lists the figures %s in order" % ",".join(FIGURES))
    check(sorted(listed) == sorted(f for f in os.listdir(out) if f.endswith(".png")),
          "figures.json lists exactly the PNGs in %s: %s" % (out, listed))
    check(manifest.get("skipped") == [], "no figure skipped")
    check(manifest["window"]["samples"] == n, "window holds all %d samples" % n)
    check(manifest.get("end_status") == log.end_status,
          "figures.json end_status %r = the log's" % manifest.get("end_status"))
    check(manifest.get("library_version") == log.library_version,
          "figures.json library_version %r = the log's" % manifest.get("library_version"))
    stick = figure_entry(manifest, "stick")
    expected = int(math.floor((times[-1] - times[0]) / 0.1 + 1e-9)) + 1
    check(stick is not None and len(stick.get("snapshot_times_s", [])) == expected,
          "stick: %d diagrams, one every 0.1 s (expected %d)"
          % (len(stick.get("snapshot_times_s", [])) if stick else -1, expected))
    check(manifest.get("reader") == "lcm", "figures.json: the log was read with lcm.EventLog "
          "(reader %r)" % manifest.get("reader"))
    data = check_data_files(out, manifest)
    check(stick is not None and isinstance(stick.get("head_travel_m"), float),
          "stick: head_travel_m %r" % (stick or {}).get("head_travel_m"))
    if "stick" in data:
        check(len(data["stick"].get("snapshots", [])) == expected,
              "stick.json holds the %d drawn diagrams" % expected)

    # The footfall numbers are salamander-analyze's; the bars are the log's foot_down runs.
    summary = os.path.join(work, "analyze.json")
    p = run([a.analyze, log_path, "--json", summary], work, "salamander-analyze")
    metrics = None
    if check(p.returncode == 0 and os.path.isfile(summary), "salamander-analyze exits 0"):
        with open(summary, encoding="utf-8") as f:
            metrics = json.load(f)
        check_metrics_from_analyze(out, manifest, data.get("footfall"), metrics, "whole log:")
    if "footfall" in data:
        check_bars(data["footfall"], foot_down, times, times[0], times[-1], "whole log:")

    # 3. a sub-window [t(N/4), t(3N/4)], footfall only
    t_from, t_to = times[n // 4], times[(3 * n) // 4]
    out = os.path.join(work, "window")
    p = run([a.plot, log_path, "--out", out, "--figures", "footfall", "--from", repr(t_from),
             "--to", repr(t_to)], work, "salamander-plot, sub-window")
    if check(p.returncode == 0, "salamander-plot --from %r --to %r exits 0" % (t_from, t_to)):
        written = ["analyze.json", "figures.json", "footfall.json", "footfall.png"]
        check(sorted(os.listdir(out)) == written,
              "--figures footfall writes only %s (found %s)" % (written, sorted(os.listdir(out))))
        check_png(os.path.join(out, "footfall.png"))
        manifest = load_manifest(out)
        _, count = independent_stance(foot_down, times, t_from, t_to)
        if manifest is not None:
            check(manifest["window"]["samples"] == count,
                  "sub-window holds %r samples, independent %d"
                  % (manifest["window"]["samples"], count))
            data = check_data_files(out, manifest)
            if metrics is not None:  # the window does not change the analyzer's numbers
                check_metrics_from_analyze(out, manifest, data.get("footfall"), metrics,
                                           "sub-window:")
            if "footfall" in data:
                check_bars(data["footfall"], foot_down, times, t_from, t_to, "sub-window:")

    # 4. the analyzer's duty factors are the share of foot-down samples in its window [ws, we)
    duty = metrics.get("duty_factor") if metrics else None
    if metrics is not None and duty is None:
        print("note: no duty factors (water trial); the footfall stance fractions are null")
    elif duty is not None:
        ws, we = metrics["window_start_s"], metrics["window_end_s"]
        want, count = independent_stance(foot_down, times, ws, we - 0.5 * log.telemetry_period_s)
        compare_stance(duty, want, "analyzer window [%g, %g), %d samples:" % (ws, we, count))

    # 5. an empty window is bad input
    late = times[-1] + 10.0
    p = run([a.plot, log_path, "--out", os.path.join(work, "empty"), "--from", repr(late)],
            work, "salamander-plot, empty window")
    check(p.returncode == 1, "an empty window exits 1")
    check(log_path in p.stderr and "empty window" in p.stderr,
          "the message names the log and says the window is empty")
    check("Traceback" not in p.stderr, "no Python traceback")

    # 6. a log read with another channel prefix holds no salamander telemetry
    p = run([a.plot, log_path, "--out", os.path.join(work, "prefix"), "--prefix", "OTHER_"],
            work, "salamander-plot --prefix OTHER_")
    check(p.returncode == 1, "a log without OTHER_BODY_STATE exits 1")
    check(log_path in p.stderr and "not a salamander log" in p.stderr
          and "SAL_BODY_STATE" in p.stderr,
          "the message names the log, says it is not a salamander log and lists its channels")

    # 7. --version, with and without a log
    p = run([a.plot, "--version"], work, "--version")
    check(p.returncode == 0 and p.stdout.startswith("salamander-plot "),
          "--version prints the tool's version")
    p = run([a.plot, log_path, "--version"], work, "LOG --version")
    check(p.returncode == 0 and ("libsalamander %s" % log.library_version) in p.stdout,
          "LOG --version prints the library version in the log (%s)" % log.library_version)


def test_synthetic(a):
    work = a.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    log_path = os.path.join(work, "synthetic.lcmlog")
    n = synthetic.write(log_path)
    period = synthetic.PERIOD_S
    print("wrote %s: %d samples (every foot down %d of %d samples per %g s cycle; head travel "
          "%g m)" % (log_path, n, synthetic.STANCE_SAMPLES, synthetic.CYCLE_SAMPLES,
                     synthetic.CYCLE_S, synthetic.HEAD_TRAVEL_M))
    log = salamander.log.read(log_path)
    check(log.reader == "lcm", "salamander.log.read uses lcm.EventLog (reader %r)" % log.reader)
    check(len(log) == n and log.end_status == "ok", "the log reads back: %d samples, end %r"
          % (len(log), log.end_status))

    # salamander-analyze --json
    summary = os.path.join(work, "analyze.json")
    p = run([a.analyze, log_path, "--json", summary], work, "salamander-analyze")
    if not check(p.returncode == 0, "salamander-analyze exits 0"):
        return
    metrics = load_json(summary, "analyze.json")
    if metrics is None:
        return
    stance_want = synthetic.STANCE_SAMPLES * period
    swing_want = (synthetic.CYCLE_SAMPLES - synthetic.STANCE_SAMPLES) * period
    for limb in LIMBS:
        duty = metrics["duty_factor"][limb]
        check(abs(duty - 0.75) <= 0.01, "analyze duty_factor %s = %r (0.75 +- 0.01)"
              % (limb, duty))
        stance = metrics["stance_durations_s"][limb]
        swing = metrics["swing_durations_s"][limb]
        check(len(stance) >= 3 and all(abs(d - stance_want) <= period + 1e-9 for d in stance),
              "analyze stance_durations_s %s = %r (each %g s +- one sample)"
              % (limb, stance, stance_want))
        check(len(swing) >= 3 and all(abs(d - swing_want) <= period + 1e-9 for d in swing),
              "analyze swing_durations_s %s = %r (each %g s +- one sample)"
              % (limb, swing, swing_want))
        check(len(metrics["stance_starts_s"][limb]) == len(stance)
              and len(metrics["swing_starts_s"][limb]) == len(swing),
              "analyze %s: one start time per phase" % limb)
        check(abs(metrics["stance_s"][limb] - stance_want) <= period + 1e-9
              and abs(metrics["swing_s"][limb] - swing_want) <= period + 1e-9,
              "analyze mean stance %r / swing %r s" % (metrics["stance_s"][limb],
                                                       metrics["swing_s"][limb]))
    check(abs(metrics["distance_m"] - synthetic.HEAD_TRAVEL_M) <= 1e-3,
          "analyze distance_m %r (0.1 m +- 1 mm)" % metrics["distance_m"])

    # salamander-plot: every figure, whole log
    out = os.path.join(work, "figs")
    manifest = plot_every_figure(a, log_path, out, work)
    if manifest is None:
        return
    check(manifest.get("reader") == "lcm", "figures.json: reader %r is lcm (lcm.EventLog)"
          % manifest.get("reader"))
    check(manifest.get("skipped") == [], "no figure skipped")
    data = check_data_files(out, manifest)
    foot = data.get("footfall")
    check_metrics_from_analyze(out, manifest, foot, metrics, "synthetic:")
    if foot is not None:
        for limb in LIMBS:
            frac = (foot.get("stance_fraction") or {}).get(limb)
            check(isinstance(frac, float) and abs(frac - 0.75) <= 0.01,
                  "footfall.json stance fraction %s = %r (75 +- 1 %%)" % (limb, frac))
        times = [float(t) for t in log.time_s]
        check_bars(foot, log.foot_down.tolist(), times, times[0], times[-1], "synthetic:")
    stick = data.get("stick")
    if stick is not None:
        for key in ("head_travel_m", "head_displacement_m"):
            v = stick.get(key)
            check(isinstance(v, float) and abs(v - synthetic.HEAD_TRAVEL_M) <= 1e-3,
                  "stick.json %s = %r (0.1 m +- 1 mm)" % (key, v))
        snaps = stick.get("snapshots", [])
        if check(len(snaps) == 31, "stick.json: %d diagrams (every 0.1 s over 3 s: 31)"
                 % len(snaps)):
            head = [(s_["x_mm"][0], s_["y_mm"][0]) for s_ in snaps]
            travel_mm = math.hypot(head[-1][0] - head[0][0], head[-1][1] - head[0][1])
            check(abs(travel_mm - 1000 * synthetic.HEAD_TRAVEL_M) <= 1.0,
                  "the drawn head moves %.4f mm from the first to the last diagram (100 +- 1)"
                  % travel_mm)
            check(all(abs(y) < 1e-9 for _, y in head), "the drawn head stays on y = 0")
            check(len(snaps[0]["x_mm"]) == 15, "each diagram has the 15 axial segments")
    act = data.get("activation")
    if act is not None:
        check(len(act.get("t_s", [])) == n and "lf_protractor" in act.get("activation", {}),
              "activation.json: %d samples per muscle" % n)
    joints = data.get("joints")
    if joints is not None:
        series = joints.get("angle_deg", {}).get("neck") or []
        want = [math.degrees(0.2 * math.sin(2 * math.pi * (i * period) / synthetic.CYCLE_S))
                for i in range(n)]
        check(len(series) == n and max(abs(x - y) for x, y in zip(series, want)) < 1e-9,
              "joints.json: the neck angle is the generator's, in degrees")

    # The built-in reader is a fallback only when asked for; it gives the same figures' data.
    out2 = os.path.join(work, "figs-python-reader")
    p = run([a.plot, log_path, "--out", out2, "--figures", "footfall", "--reader", "python"],
            work, "salamander-plot --reader python")
    m2 = load_manifest(out2) if p.returncode == 0 else None
    if check(m2 is not None and m2.get("reader") == "python",
             "--reader python reads with the built-in reader"):
        d2 = load_json(os.path.join(out2, "footfall.json"), "footfall.json (python reader)")
        check(d2 is not None and foot is not None and d2.get("bars_s") == foot.get("bars_s"),
              "both readers give the same footfall bars")


def expect_bad(a, args, needle, what):
    p = run([a.plot] + args, a.work, what)
    check(p.returncode == 1, "%s exits 1" % what)
    check(needle in p.stderr, "%s: the message names %r" % (what, needle))
    check("Traceback" not in p.stderr, "%s: no Python traceback" % what)
    return p


def test_bad_input(a):
    work = a.work
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "out")

    missing = os.path.join(work, "no-such-trial.lcmlog")
    p = expect_bad(a, [missing, "--out", out], missing, "a missing log")
    check("no such file" in p.stderr, "a missing log: the message says 'no such file'")
    check(not os.path.exists(out), "a missing log: no output folder is created")

    text = os.path.join(work, "notes.txt")
    with open(text, "w", encoding="utf-8") as f:
        f.write("this is not an LCM log\n" * 50)
    p = expect_bad(a, [text, "--out", out], text, "a text file")
    check("not a salamander log" in p.stderr, "a text file: 'not a salamander log'")

    p = expect_bad(a, [work, "--out", out], work, "a folder as LOG")

    p = expect_bad(a, [missing, "--out", out, "--figures", "stick,gait"], "gait",
                   "an unknown figure")
    p = expect_bad(a, [missing, "--out", out, "--every", "0"], "--every", "--every 0")
    p = expect_bad(a, [missing, "--out", out, "--from", "2", "--to", "1"], "--from",
                   "--from after --to")
    p = expect_bad(a, [missing], "--out", "no --out")

    # salamander-analyze fails on a log without a trial record: the plot says so (exit 1)
    norecord = os.path.join(work, "no-record.lcmlog")
    synthetic.write(norecord, duration_s=0.5, record=False)
    p = expect_bad(a, [norecord, "--out", out], norecord, "a log salamander-analyze rejects")
    check("salamander-analyze failed" in p.stderr and "TRIAL_RECORD" in p.stderr
          and len(p.stderr.strip().splitlines()) == 1,
          "one line says salamander-analyze failed and why (%r)" % p.stderr.strip())
    p = run([a.plot, norecord, "--out", os.path.join(work, "stick-only"), "--figures", "stick"],
            work, "no trial record, --figures stick (needs no metrics)")
    check(p.returncode == 0, "figures without metrics do not run salamander-analyze")
    p = expect_bad(a, [norecord, "--out", out, "--analyze", os.path.join(work, "no-analyze")],
                   "no-analyze", "--analyze with a missing executable")
    check("no such executable" in p.stderr, "--analyze missing: 'no such executable'")

    # salamander-analyze itself: one clear line naming the log, exit 1
    if a.analyze:
        for path, needle, what in ((missing, missing, "analyze: a missing log"),
                                   (text, text, "analyze: a text file"),
                                   (norecord, "TRIAL_RECORD", "analyze: no trial record")):
            p = run([a.analyze, path, "--json", os.path.join(work, "a.json")], work, what)
            check(p.returncode == 1 and needle in p.stderr
                  and p.stderr.startswith("salamander-analyze: "),
                  "%s exits 1 with one message naming %r" % (what, needle))

    p = run([a.plot, "--help"], work, "--help")
    check(p.returncode == 0 and "footfall" in p.stdout and "--every" in p.stdout,
          "--help exits 0 and describes the figures and options")


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="mode", required=True)
    t = sub.add_parser("trial")
    t.add_argument("--plot", required=True)
    t.add_argument("--sim", required=True)
    t.add_argument("--analyze", required=True)
    t.add_argument("--config", required=True)
    t.add_argument("--duration", type=float, required=True)
    t.add_argument("--work", required=True)
    b = sub.add_parser("bad-input")
    b.add_argument("--plot", required=True)
    b.add_argument("--analyze")
    b.add_argument("--work", required=True)
    y = sub.add_parser("synthetic")
    y.add_argument("--plot", required=True)
    y.add_argument("--analyze", required=True)
    y.add_argument("--work", required=True)
    a = ap.parse_args()
    {"trial": test_trial, "bad-input": test_bad_input, "synthetic": test_synthetic}[a.mode](a)
    if failures:
        print("\n%d check(s) failed:\n  %s" % (len(failures), "\n  ".join(failures)))
        return 1
    print("\nall checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
