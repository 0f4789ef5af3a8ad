"""Tests of salamander-plot (docs/figures.md), run by ctest (tests/plot.cmake, label "figures").

  test_plot.py trial --plot PLOT --sim SIM --analyze ANALYZE --config NAME --duration S --work DIR
      Runs one trial to a log, draws every figure and checks the PNGs, figures.json and the
      footfall stance fractions (whole log, a sub-window, and the analyzer's cycle window)
      against values computed here from the log; checks the empty-window error.
  test_plot.py bad-input --plot PLOT --work DIR
      A missing log, a file that is not a salamander log and bad options exit 1 with a message
      naming the file (or the option).

Needs numpy and the `salamander` package (PYTHONPATH) in this interpreter. The plot tool itself
is run with PYTHONPATH removed, so it must find the package on its own.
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


def load_manifest(out_dir):
    path = os.path.join(out_dir, "figures.json")
    if not check(os.path.isfile(path), "figures.json exists in %s" % out_dir):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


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
    p = run([a.plot, log_path, "--out", out, "--every", "0.1"], work, "salamander-plot")
    if not check(p.returncode == 0, "salamander-plot exits 0"):
        return
    for name in FIGURES:
        check_png(os.path.join(out, name + ".png"))
    manifest = load_manifest(out)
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
    foot = figure_entry(manifest, "footfall")
    want = {limb: sum(1 for row in foot_down if row[k]) / n for k, limb in enumerate(LIMBS)}
    print("independent stance fractions over the whole log (%d samples): %s" % (n, want))
    if check(foot is not None and "stance_fraction" in foot, "footfall has stance_fraction"):
        compare_stance(foot["stance_fraction"], want, "whole log:")
        check(foot.get("samples") == n, "footfall counted %r samples = %d"
              % (foot.get("samples"), n))

    # 3. a sub-window [t(N/4), t(3N/4)], footfall only
    t_from, t_to = times[n // 4], times[(3 * n) // 4]
    out = os.path.join(work, "window")
    p = run([a.plot, log_path, "--out", out, "--figures", "footfall", "--from", repr(t_from),
             "--to", repr(t_to)], work, "salamander-plot, sub-window")
    if check(p.returncode == 0, "salamander-plot --from %r --to %r exits 0" % (t_from, t_to)):
        check(sorted(os.listdir(out)) == ["figures.json", "footfall.png"],
              "--figures footfall writes only footfall.png and figures.json")
        check_png(os.path.join(out, "footfall.png"))
        manifest = load_manifest(out)
        want, count = independent_stance(foot_down, times, t_from, t_to)
        if manifest is not None:
            check(manifest["window"]["samples"] == count,
                  "sub-window holds %r samples, independent %d"
                  % (manifest["window"]["samples"], count))
            entry = figure_entry(manifest, "footfall")
            compare_stance(entry["stance_fraction"] if entry else {}, want, "sub-window:")

    # 4. the analyzer's cycle window [ws, we) gives its duty factors (ground trials)
    summary = os.path.join(work, "analyze.json")
    p = run([a.analyze, log_path, "--json", summary], work, "salamander-analyze")
    if check(p.returncode == 0 and os.path.isfile(summary), "salamander-analyze exits 0"):
        with open(summary, encoding="utf-8") as f:
            metrics = json.load(f)
        duty = metrics.get("duty_factor")
        if duty is None:
            print("note: no duty factors (water trial); skipping the analyzer comparison")
        else:
            ws, we = metrics["window_start_s"], metrics["window_end_s"]
            period = log.telemetry_period_s
            out = os.path.join(work, "cycles")
            p = run([a.plot, log_path, "--out", out, "--figures", "footfall", "--from",
                     repr(ws), "--to", repr(we - 0.5 * period)], work,
                    "salamander-plot, analyzer window")
            manifest = load_manifest(out) if p.returncode == 0 else None
            if check(manifest is not None, "salamander-plot on the analyzer window exits 0"):
                entry = figure_entry(manifest, "footfall")
                got = entry["stance_fraction"] if entry else {}
                for limb in LIMBS:
                    check(abs(got[limb] - duty[limb]) <= TOL,
                          "analyzer window [%g, %g): stance %s = %r, analyzer duty_factor %r"
                          % (ws, we, limb, got[limb], duty[limb]))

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
    b.add_argument("--work", required=True)
    a = ap.parse_args()
    {"trial": test_trial, "bad-input": test_bad_input}[a.mode](a)
    if failures:
        print("\n%d check(s) failed:\n  %s" % (len(failures), "\n  ".join(failures)))
        return 1
    print("\nall checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
