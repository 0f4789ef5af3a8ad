"""Runs every ```python block of the given Markdown files, each in a fresh interpreter, as
written (docs/python.md, the README's "From Python"): an example that raises fails the test.

usage: run_doc_examples.py FILE.md...
"""
import re
import subprocess
import sys

failures = 0
count = 0
for path in sys.argv[1:]:
    text = open(path, encoding="utf-8").read()
    for m in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M):
        count += 1
        line = text.count("\n", 0, m.start()) + 2
        p = subprocess.run([sys.executable, "-c", m.group(1)], capture_output=True, text=True)
        where = "%s:%d" % (path, line)
        if p.returncode != 0:
            failures += 1
            print("FAIL %s (exit %d)\n%s%s" % (where, p.returncode, p.stdout, p.stderr))
        else:
            print("ok   %s: %s" % (where, p.stdout.strip().replace("\n", " | ")[:200]))
print("%d example(s), %d failure(s)" % (count, failures))
sys.exit(1 if failures or count == 0 else 0)
