#!/usr/bin/env bash
# Sets up (system packages), builds and runs the whole test suite:
#   1. the Release build and every ctest test;
#   2. the config fuzzers (clang-14 + libFuzzer: 30 s each with a fixed seed, corpus replay);
#   3. the unit and integration tests again under AddressSanitizer + UBSan (gcc).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
start=$(date +%s)
cmake --preset default
cmake --build --preset default
ctest --preset default ${CTEST_ARGS:-}
echo "== release suite: $(( $(date +%s) - start )) s"
t=$(date +%s)
cmake --preset fuzz
cmake --build --preset fuzz
ctest --preset fuzz
echo "== fuzz suite: $(( $(date +%s) - t )) s"
t=$(date +%s)
cmake --preset asan
cmake --build --preset asan
ctest --preset asan
echo "== sanitizer suite: $(( $(date +%s) - t )) s; total $(( $(date +%s) - start )) s"
