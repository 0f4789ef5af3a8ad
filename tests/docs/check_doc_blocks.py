"""Every fenced code block of README.md and docs/*.md is run by a test or says why it is not
(issue 20 item 11). The line before a block's fence (blank lines skipped) is one of:

  <!-- doc: run -->                 a shell block this script runs (bash -e, in a fresh folder
                                    where `build` is the build tree); it must exit 0, and every
                                    file a `# ...` comment line of the block names (a word with a
                                    '/' and an extension, e.g. figs/stick.png) must exist after it
  <!-- doc: not run: REASON -->     not run, for the reason given (root, the network, minutes of
                                    CPU, tracked files, a placeholder path, a fragment tested
                                    elsewhere: say where)
  <!-- readme-example: ... -->      the README's C++ example, built and run by the consumer test

and ```python blocks of the files given with --python are run by the python_docs test.
An unmarked block fails this test, naming its file and line.

usage: check_doc_blocks.py --root SRC --build BUILD [--python FILE.md ...] [--list]
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile
import time

FENCE = re.compile(r"^(\s*)(```|~~~)")
MARK = re.compile(r"^<!--\s*(doc:\s*run|doc:\s*not run:\s*(?P<reason>.*\S)|readme-(?:example|plugin):.*\S)\s*-->\s*$")


def blocks(path):
    """(line number, info string, body lines, marker or None) of each fenced block."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out, i = [], 0
    while i < len(lines):
        # A fence may be indented (a block inside a list item) and may be ``` or ~~~; it closes
        # at the same indent and fence.
        f = FENCE.match(lines[i])
        if f:
            indent, fence = f.group(1), f.group(2)
            j = i + 1
            while j < len(lines) and not lines[j].startswith(indent + fence):
                j += 1
            k = i - 1
            while k >= 0 and not lines[k].strip():
                k -= 1
            m = MARK.match(lines[k].strip()) if k >= 0 else None
            body = [ln[len(indent):] if ln.startswith(indent) else ln for ln in lines[i + 1:j]]
            out.append((i + 1, lines[i].strip()[3:].strip(), body, m))
            i = j + 1
        else:
            i += 1
    return out


def main():
    ap = argparse.ArgumentParser(allow_abbrev=False)
    ap.add_argument("--root", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--python", nargs="*", default=[], help="Markdown files whose python blocks python_docs runs")
    ap.add_argument("--list", action="store_true", help="list the blocks and their marks, run nothing")
    a = ap.parse_args()
    root = os.path.abspath(a.root)
    files = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    python_files = {os.path.abspath(os.path.join(root, p)) for p in a.python}
    bad, runs, counts = [], [], {"run": 0, "not run": 0, "readme-example": 0, "python_docs": 0}
    for f in files:
        rel = os.path.relpath(f, root)
        for line, info, body, m in blocks(f):
            where = "%s:%d" % (rel, line)
            if m is None:
                if info == "python" and f in python_files:
                    counts["python_docs"] += 1
                    continue
                bad.append("%s: a ```%s block without a mark (<!-- doc: run --> or <!-- doc: not run: REASON -->)"
                           % (where, info))
                continue
            kind = m.group(1)
            if kind.startswith("readme-"):
                counts["readme-example"] += 1
            elif m.group("reason"):
                counts["not run"] += 1
            else:
                if info not in ("sh", "bash"):
                    bad.append("%s: <!-- doc: run --> on a ```%s block (only sh blocks are run)" % (where, info))
                    continue
                counts["run"] += 1
                runs.append((where, body))
            if a.list:
                print("%-28s %-8s %s" % (where, info or "-", kind))
    for msg in bad:
        print("FAIL " + msg)
    if a.list:
        return 1 if bad else 0
    failures = len(bad)
    for where, body in runs:
        with tempfile.TemporaryDirectory(prefix="docblock-") as d:
            os.symlink(os.path.abspath(a.build), os.path.join(d, "build"))
            t0 = time.time()
            p = subprocess.run(["bash", "-e", "-c", "\n".join(body)], cwd=d, capture_output=True, text=True)
            took = time.time() - t0
            if p.returncode != 0:
                failures += 1
                print("FAIL %s: exit %d after %.1f s\n%s%s" % (where, p.returncode, took, p.stdout[-2000:], p.stderr[-2000:]))
                continue
            # Files the block's comments promise.
            missing = []
            for ln in body:
                if ln.lstrip().startswith("#"):
                    for word in ln.lstrip("# ").split():
                        word = word.strip(",.;:()[]'\"")
                        if "/" in word and re.search(r"\.[A-Za-z0-9]+$", word) and not word.startswith(("http", "/")):
                            if not os.path.exists(os.path.join(d, word)):
                                missing.append(word)
            if missing:
                failures += 1
                print("FAIL %s: ran (%.1f s) but the files its comments name are missing: %s" % (where, took, ", ".join(missing)))
            else:
                print("ok   %s: ran in %.1f s" % (where, took))
    print("%d block(s): %d run here, %d by python_docs, %d by the consumer test, %d not run with a reason; "
          "%d failure(s)" % (sum(counts.values()), counts["run"], counts["python_docs"], counts["readme-example"],
                             counts["not run"], failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
