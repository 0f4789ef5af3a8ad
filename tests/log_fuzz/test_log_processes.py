#!/usr/bin/env python3
"""ctest log_framing_cross_check and log_fuzz_processes: damaged logs through the C++ and the
Python framing checks, and through salamander-analyze and the Python reader as processes.

    test_log_processes.py MODE --log REAL.lcmlog --analyze EXE --check EXE --work DIR [--cases N]

MODE:
  cross_check  Hand-made damaged copies of a real log (the issue's 60-byte file, bad sync words,
               event numbers and lengths in the middle, trailing bytes, every truncation of the
               last three events) and N fuzz cases: `salamander-log-check` (C++ CheckLogFraming)
               and `python -m salamander.log --check` (Python check_framing) print the same line,
               verdict and message, for every file; salamander.log.read() agrees with the verdict
               (raises LogError with that message when corrupt, warns LogCutShortWarning with it
               when cut short) and reads exactly the whole events.
  processes    N fuzz cases (truncations and byte flips, fixed seed) through `salamander-analyze
               CASE --json` and `python -m salamander.log CASE`, each with a time limit: exit 0
               or 1 only, never a signal; exit 1 names the file; a corrupt log is exit 1 naming
               the byte offset; a log cut short is a warning ("cut short after event N") and, if
               it holds the trial record and a sample, exit 0 with the analysis.
"""
import argparse
import concurrent.futures
import os
import random
import shutil
import struct
import subprocess
import sys
import warnings

ap = argparse.ArgumentParser()
ap.add_argument("mode", choices=["cross_check", "processes"])
ap.add_argument("--log", required=True)
ap.add_argument("--analyze", required=True)
ap.add_argument("--check", required=True)
ap.add_argument("--work", required=True)
ap.add_argument("--cases", type=int, default=200)
ap.add_argument("--seed", type=int, default=20261217)
ap.add_argument("--time-limit", type=float, default=60.0, help="per process, s")
A = ap.parse_args()

import salamander.log as L  # noqa: E402  (PYTHONPATH from ctest)

failures = []


def check(cond, msg):
    if not cond:
        print("FAIL " + msg, flush=True)
        failures.append(msg)
    return cond


def events(b):
    """Start offsets of the events of a well-formed log, then its size."""
    starts, pos = [], 0
    while pos < len(b):
        starts.append(pos)
        _s, _n, _t, cl, dl = struct.unpack(">Iqqii", b[pos:pos + 28])
        pos += 28 + cl + dl
    return starts + [len(b)]


ORIGINAL = open(A.log, "rb").read()
STARTS = events(ORIGINAL)
check(len(STARTS) > 100 and L.check_framing(A.log).verdict == "ok",
      "the real log %s is ok and has more than 100 events" % A.log)


def fuzz_cases(n, seed):
    """(name, bytes, truncation_only) for n cases, the kinds of tests/test_log_fuzz.cpp."""
    rng = random.Random(seed)
    out = []
    for i in range(n):
        b = bytearray(ORIGINAL)
        k = rng.randrange(5)
        if k == 0:
            del b[rng.randrange(len(b)):]
        elif k == 1:
            for _ in range(1 + rng.randrange(4)):
                b[rng.randrange(len(b))] = rng.randrange(256)
        elif k == 2:
            b[STARTS[rng.randrange(len(STARTS) - 1)] + rng.randrange(28)] = rng.randrange(256)
        elif k == 3:
            at = STARTS[rng.randrange(len(STARTS) - 1)] + 28 + rng.randrange(64)
            if at < len(b):
                b[at] ^= 1 << rng.randrange(8)
        else:
            b[STARTS[rng.randrange(len(STARTS) - 1)] + rng.randrange(28)] = rng.randrange(256)
            del b[rng.randrange(len(b)):]
        out.append(("fuzz-%03d" % i, bytes(b), k == 0))
    return out


def crafted_cases():
    b = ORIGINAL
    s = STARTS

    def put(buf, at, fmt, v):
        buf = bytearray(buf)
        buf[at:at + struct.calcsize(fmt)] = struct.pack(fmt, v)
        return bytes(buf)

    out = [("empty", b""), ("whole", b),
           ("issue-60-bytes", put(b[:60], 24, ">i", 0x7FFFFFFF)),
           ("data-length-negative", put(b, s[3] + 24, ">i", -5)),
           ("channel-length-0", put(b, s[9] + 20, ">i", 0)),
           ("channel-length-300", put(b, s[9] + 20, ">i", 300)),
           ("channel-byte-not-ascii", put(b, s[9] + 28 + 2, ">B", 0xC6)),
           ("bad-sync-middle", put(b, s[40], ">I", 0xDEADBEEF)),
           ("event-number-middle", put(b, s[41] + 4, ">q", 7)),
           ("length-plus-one-middle", put(b, s[12] + 24, ">i", struct.unpack(">i", b[s[12] + 24:s[12] + 28])[0] + 1)),
           ("trailing-junk", b + b"junk"),
           ("trailing-1-byte", b + b"\x12"),
           ("trailing-sync-prefix", b + b"\xED\xA1\xDA"),
           ("trailing-event-number-prefix-ok", b + b"\xED\xA1\xDA\x01\x00\x00"),
           ("trailing-event-number-prefix-bad", b + b"\xED\xA1\xDA\x01\x00\x09")]
    # Every cut inside the last three events, and inside the first.
    for cut in list(range(s[-4], s[-1])) + list(range(0, s[1] + 1)):
        out.append(("cut-%06d" % cut, b[:cut]))
    return out


def write_cases(cases, sub):
    d = os.path.join(A.work, sub)
    if os.path.exists(d):
        shutil.rmtree(d)
    os.makedirs(d)
    paths = []
    for c in cases:
        p = os.path.join(d, c[0] + ".lcmlog")
        with open(p, "wb") as f:
            f.write(c[1])
        paths.append(p)
    return paths


def run(cmd, env=None):
    try:
        return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              timeout=A.time_limit, env=env)
    except subprocess.TimeoutExpired:
        return None


def cross_check():
    cases = crafted_cases() + [c[:2] for c in fuzz_cases(A.cases, A.seed)]
    paths = write_cases(cases, "cross_check")
    cpp = run([A.check] + paths)
    py = run([sys.executable, "-m", "salamander.log", "--check"] + paths)
    if not check(cpp is not None and py is not None, "both checkers finished within %g s" % A.time_limit):
        return
    check(cpp.returncode in (0, 1) and py.returncode in (0, 1) and cpp.returncode == py.returncode,
          "both checkers exit 0/1 alike (C++ %d, Python %d)" % (cpp.returncode, py.returncode))
    cl, pl = cpp.stdout.splitlines(), py.stdout.splitlines()
    check(len(cl) == len(paths) and len(pl) == len(paths),
          "one line per file (%d files; C++ %d lines, Python %d)" % (len(paths), len(cl), len(pl)))
    verdicts = {}
    for p, a, b in zip(paths, cl, pl):
        check(a == b, "same verdict and message for %s:\n  C++:    %s\n  Python: %s" % (p, a, b))
        check(("'%s'" % p) in a, "the message names the file: %s" % a)
        verdicts[a.split(" ", 1)[0]] = verdicts.get(a.split(" ", 1)[0], 0) + 1
    print("verdicts over %d files: %s" % (len(paths), verdicts))
    check(all(verdicts.get(v, 0) > 0 for v in L.VERDICTS), "every verdict occurs: %s" % verdicts)
    expect = {"empty": "ok", "whole": "ok", "issue-60-bytes": "corrupt", "data-length-negative": "corrupt",
              "channel-length-0": "corrupt", "channel-length-300": "corrupt", "channel-byte-not-ascii": "corrupt", "bad-sync-middle": "corrupt",
              "event-number-middle": "corrupt", "length-plus-one-middle": "corrupt", "trailing-junk": "corrupt",
              "trailing-1-byte": "corrupt", "trailing-sync-prefix": "cut_short",
              "trailing-event-number-prefix-ok": "cut_short", "trailing-event-number-prefix-bad": "corrupt"}
    for (name, _), line in zip(cases, cl):
        if name in expect:
            check(line.startswith(expect[name] + " "), "%s is %s: %s" % (name, expect[name], line))
    check("is corrupt at byte offset 24 (event 0): data length 2147483647, expected 0 to 268435456" in cl[2],
          "the issue's 60-byte file: %s" % cl[2])
    # salamander.log.read agrees with the verdict, and reads exactly the whole events.
    for p, line in zip(paths, cl):
        fr = L.check_framing(p)
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                log = L.read(p, backend="lcm")
            cut = [w for w in caught if issubclass(w.category, L.LogCutShortWarning)]
            check(fr.verdict != "corrupt", "read() raised for the corrupt %s" % p)
            check((fr.verdict == "cut_short") == bool(cut) and all(str(w.message) == fr.message for w in cut),
                  "read() warns LogCutShortWarning with the message exactly when cut short: %s" % p)
            check(sum(log.channel_counts.values()) == fr.complete_events and log.framing.verdict == fr.verdict,
                  "read() read the %d whole events of %s" % (fr.complete_events, p))
        except L.LogError as e:
            if fr.verdict == "corrupt":
                check(str(e) == fr.message, "read() raises the framing message: %s" % e)
            else:
                check(("'%s'" % p) in str(e) or repr(p) in str(e), "a decode error names the file: %s" % e)


def processes():
    cases = fuzz_cases(A.cases, A.seed)
    paths = write_cases(cases, "processes")

    def one(i):
        name, data, truncation_only = cases[i]
        p = paths[i]
        fr = L.check_framing(p)
        a = run([A.analyze, p, "--json", p + ".json"])
        r = run([sys.executable, "-m", "salamander.log", p])
        return i, fr, truncation_only, a, r

    outcomes = {}
    with concurrent.futures.ThreadPoolExecutor(2) as ex:
        for i, fr, truncation_only, a, r in ex.map(one, range(len(cases))):
            p = paths[i]
            for tool, res in (("salamander-analyze", a), ("python -m salamander.log", r)):
                if not check(res is not None, "%s %s finished within %g s" % (tool, p, A.time_limit)):
                    continue
                key = "%s exit %d" % (tool, res.returncode)
                outcomes[key] = outcomes.get(key, 0) + 1
                check(res.returncode in (0, 1), "%s %s: exit 0 or 1, got %d (a negative code is a signal); "
                      "stderr: %s" % (tool, p, res.returncode, res.stderr.strip()[-400:]))
                if res.returncode == 1:
                    check(p in res.stderr, "%s %s: the error names the file: %s" % (tool, p, res.stderr.strip()))
                if fr.verdict == "corrupt":
                    check(res.returncode == 1 and fr.message in res.stderr and "byte offset" in res.stderr,
                          "%s %s: corrupt is exit 1 with the framing message: %s" % (tool, p, res.stderr.strip()))
                if fr.verdict == "cut_short":
                    check("warning: " + fr.message in res.stderr or res.returncode == 1,
                          "%s %s: cut short warns: %s" % (tool, p, res.stderr.strip()))
                if truncation_only:
                    # salamander-analyze needs the trial record and a BODY_STATE (events 0 and 2:
                    # the manifest, since 0.2, is event 1); the Python reader reads any whole events.
                    holds_data = fr.complete_events >= 3 or tool != "salamander-analyze"
                    check(res.returncode == (0 if holds_data else 1),
                          "%s %s: a truncation to %d whole events exits %d (got %d): %s"
                          % (tool, p, fr.complete_events, 0 if holds_data else 1, res.returncode,
                             res.stderr.strip()))
            if a is not None and a.returncode == 0:
                check(os.path.getsize(p + ".json") > 0, "salamander-analyze %s wrote its JSON" % p)
    print("outcomes over %d cases: %s" % (len(cases), outcomes))
    check(outcomes.get("salamander-analyze exit 0", 0) > 0 and outcomes.get("salamander-analyze exit 1", 0) > 0,
          "both exit codes occur")


{"cross_check": cross_check, "processes": processes}[A.mode]()
print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
