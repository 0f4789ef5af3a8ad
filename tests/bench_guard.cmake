# The implicit stepper's accuracy guards (bench/guard.py; docs/performance.md, "Accuracy guards of
# the implicit stepper"): ctest bench_guard runs tests/bench/test_guard.py, ~40 s here. It checks
# the reference keys (a model or trial value change makes a reference stale, a comment edit does
# not), the guard arithmetic on synthetic data, the error paths (exit 2 naming the command that
# remakes a reference) and one real 0.3 s self-test run, whose references stay in
# <build>/guard-selftest/. The guards themselves (CPU-hours of references) are a command, not a test.
#
# The Python is bench/run.sh's: $BENCH_PYTHON, else /usr/bin/python3 (Debian's numpy reads the
# logs). Labels: "bench" as bench_smoke, and "processes" so that the sanitizer suite (which
# excludes it, CMakePresets.json) does not run its dozens of simulator processes.

if(TARGET salamander-sim)
  if(DEFINED ENV{BENCH_PYTHON})
    set(_sal_guard_py "$ENV{BENCH_PYTHON}")
  elseif(EXISTS /usr/bin/python3)
    set(_sal_guard_py /usr/bin/python3)
  else()
    find_program(_sal_guard_py NAMES python3)
  endif()
  add_test(NAME bench_guard
    COMMAND ${_sal_guard_py} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_guard.py --build-dir ${PROJECT_BINARY_DIR})
  set_tests_properties(bench_guard PROPERTIES
    LABELS "bench;processes" TIMEOUT 300 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;BENCH_PYTHON=${_sal_guard_py}")
endif()
