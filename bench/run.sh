#!/usr/bin/env bash
# libsalamander speed benchmark: one command, prints every figure (docs/performance.md).
#   bench/run.sh                 # everything: speed (5 runs x 5 s per setting), callgrind split,
#                                # MuJoCo side by side, accuracy guard (references cached)
#   bench/run.sh --quick         # 1 run of 1 s per setting
#   bench/run.sh --smoke         # 0.2 s of one config, checks the rows (the ctest 'bench')
#   bench/run.sh --help          # every option
#   bench/run.sh guard MODE ...  # the implicit stepper's accuracy guards (bench/guard.py: check,
#                                # calibrate, references, status; full-length trials only)
# Uses the build tree's tools/salamander-sim (--build-dir DIR or $SALAMANDER_BUILD_DIR; default
# build/, else build-bench/). Python: $BENCH_PYTHON, else /usr/bin/python3 (Debian's numpy for
# reading logs), else python3 from PATH.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
py=${BENCH_PYTHON:-}
if [ -z "$py" ]; then
  if [ -x /usr/bin/python3 ]; then py=/usr/bin/python3; else py=$(command -v python3); fi
fi
if [ "${1:-}" = guard ]; then
  shift
  exec "$py" -u "$here/guard.py" "$@"
fi
exec "$py" -u "$here/bench.py" "$@"
