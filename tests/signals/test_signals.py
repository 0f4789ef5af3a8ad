#!/usr/bin/env python3
"""ctest sim_signals: salamander-sim stops cleanly on SIGINT/SIGTERM (docs/telemetry.md, "Signals").

    test_signals.py SIM LOG_INFO WORKDIR

For SIGINT and SIGTERM: `salamander-sim --config standing --duration 30 --log L --summary-json J`
(not paced) gets the signal ~1.5 s after the trial started. Expected: exit code 130 / 143 (an
exit, not a death by the signal); J has "status": "interrupted"; the log's TRIAL_END status is
"interrupted"; the last logged sample's time, and TRIAL_END's time, equal J's sim_time_s
exactly; the printed summary says interrupted.

A second signal: the process is stopped (SIGSTOP), gets SIGINT and then SIGTERM, and is
continued, so the second signal surely arrives while the first is being handled. Expected: it
exits at once with 128 + the signal handled second (130 or 143; _exit, so no --summary-json,
unlike any single-signal stop), and the log is still
readable (ReadLog succeeds, samples present).

Python only drives the processes; the log is read by LOG_INFO (tests/lcm_live/log_info.cpp,
salamander::ReadLog). Only the processes started here are signalled, by pid.
"""
import json
import os
import signal
import subprocess
import sys
import time

SIM, LOG_INFO, WORK = sys.argv[1:4] if len(sys.argv) == 4 else sys.exit(__doc__)
os.makedirs(WORK, exist_ok=True)
failures = []


def check(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg, flush=True)
    if not cond:
        failures.append(msg)
    return cond


def log_info(path):
    p = subprocess.run([LOG_INFO, path], capture_output=True, text=True)
    info = {"rc": p.returncode, "stderr": p.stderr.strip(), "channels": {}}
    for line in p.stdout.splitlines():
        k, _, v = line.partition(" ")
        if k == "channel":
            name, n = v.split()
            info["channels"][name] = int(n)
        else:
            info[k] = v
    return info


def start(name, extra=()):
    log = os.path.join(WORK, name + ".lcmlog")
    js = os.path.join(WORK, name + ".json")
    for f in (log, js):
        if os.path.exists(f):
            os.remove(f)
    out = open(os.path.join(WORK, name + ".out"), "w")
    args = [SIM, "--config", "standing", "--duration", "30", "--log", log, "--summary-json", js, *extra]
    print("$ " + " ".join(args), flush=True)
    proc = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT)
    return proc, log, js, out


def wait_running(proc, log, at_least_s=1.5):
    """Waits >= at_least_s and until the trial loop writes samples (signal handlers installed)."""
    t0 = time.monotonic()
    last = -1
    while True:
        if proc.poll() is not None:
            raise SystemExit("salamander-sim exited early with %s" % proc.returncode)
        size = os.path.getsize(log) if os.path.exists(log) else 0
        if time.monotonic() - t0 >= at_least_s and last > 0 and size > last:
            return
        last = size
        if time.monotonic() - t0 > 60:
            raise SystemExit("salamander-sim wrote no samples within 60 s")
        time.sleep(0.05)


def finish(proc, out, timeout=30):
    try:
        rc = proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        rc = None
    out.close()
    return rc


def one_signal(sig):
    name = "sig" + signal.Signals(sig).name[3:].lower()
    print("\n== %s: one %s" % (name, signal.Signals(sig).name), flush=True)
    proc, log, js, out = start(name)
    wait_running(proc, log)
    t_sig = time.monotonic()
    proc.send_signal(sig)
    rc = finish(proc, out)
    took = time.monotonic() - t_sig
    check(rc == 128 + sig, "exit code %s == %d (exited %.3f s after the signal)" % (rc, 128 + sig, took))
    with open(os.path.join(WORK, name + ".out")) as f:
        text = f.read()
    check("status: interrupted" in text, "the printed summary says 'status: interrupted'")
    if not check(os.path.exists(js), "summary JSON written"):
        return
    with open(js) as f:
        summary = json.load(f)
    check(summary.get("status") == "interrupted", 'summary "status": %r == "interrupted"' % summary.get("status"))
    t = summary.get("sim_time_s")
    check(isinstance(t, float) and 0 < t < 30, "summary sim_time_s %r: stopped early" % t)
    info = log_info(log)
    if not check(info["rc"] == 0, "ReadLog succeeds %s" % info["stderr"]):
        return
    check(info.get("end_status") == "interrupted", "log TRIAL_END status %r == interrupted" % info.get("end_status"))
    last = float(info.get("last_time_s", "nan"))
    end = float(info.get("end_time_s", "nan"))
    # %.17g on both sides: equal strings of digits <=> equal doubles.
    check(last == t, "last logged sample time %r == summary sim_time_s %r (exactly)" % (last, t))
    check(end == t, "TRIAL_END time_s %r == summary sim_time_s %r (exactly)" % (end, t))
    check(int(info["last_utime"]) == round(t * 1e6), "last sample utime %s == round(sim_time_s * 1e6)" % info["last_utime"])
    n = int(info["samples"])
    ch = info["channels"]
    check(all(ch.get("SAL_" + c) == n for c in ("BODY_STATE", "MUSCLE_ACTIVATION", "FOOT_CONTACT", "CONTROLLER_STATE"))
          and ch.get("SAL_TRIAL_RECORD") == 1 and ch.get("SAL_TRIAL_END") == 1,
          "log holds 1 record, %d samples on each sample channel, 1 end: %s" % (n, ch))
    print("     %s: stopped at t = %r s after %d samples" % (name, t, n), flush=True)


def two_signals():
    name = "sig2"
    print("\n== %s: SIGINT then SIGTERM while the first is handled" % name, flush=True)
    proc, log, js, out = start(name)
    wait_running(proc, log)
    # Both pending at once: on SIGCONT the kernel delivers both before the main code runs again;
    # whichever handler runs second sees the stop flag and calls _exit(128 + its signal).
    proc.send_signal(signal.SIGSTOP)
    time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    proc.send_signal(signal.SIGTERM)
    t_sig = time.monotonic()
    proc.send_signal(signal.SIGCONT)
    rc = finish(proc, out, timeout=10)
    took = time.monotonic() - t_sig
    check(rc in (128 + signal.SIGINT, 128 + signal.SIGTERM),
          "exit code %s in (130, 143): an exit, not a death by the signal" % rc)
    check(took < 2, "exited at once (%.3f s after the second signal)" % took)
    check(not os.path.exists(js), "no summary JSON (the normal shutdown was skipped)")
    info = log_info(log)
    check(info["rc"] == 0, "the log is still readable: ReadLog succeeds %s" % info["stderr"])
    n = int(info.get("samples", 0))
    check(n > 0 and info["channels"].get("SAL_TRIAL_RECORD") == 1,
          "log holds the record and %d samples (end status %s)" % (n, info.get("end_status")))


one_signal(signal.SIGINT)
one_signal(signal.SIGTERM)
two_signals()
if failures:
    print("\n%d check(s) failed:\n  " % len(failures) + "\n  ".join(failures))
    sys.exit(1)
print("\nPASS")
