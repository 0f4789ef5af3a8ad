# Benchmark smoke test (ctest label "bench"): `bench/run.sh --smoke` runs 0.2 s of one trial
# config (walking, else cpg-walking) with logging off and on and reads the log back; the test
# passes when it exits 0 and prints both speed rows and the log check. No profiler, no MuJoCo,
# no pip: nothing is downloaded. The full benchmark is a command, not a test (docs/performance.md).
#
# This file has two roles: included by tests/CMakeLists.txt it adds the test; run as
#   cmake -DSOURCE_DIR=<src> -DBUILD_DIR=<build> -P tests/bench.cmake
# it is the test's driver (runs the smoke and checks its output).

if(CMAKE_SCRIPT_MODE_FILE)
  foreach(_v SOURCE_DIR BUILD_DIR)
    if(NOT ${_v})
      message(FATAL_ERROR "bench.cmake: -D${_v}=... is required")
    endif()
  endforeach()
  execute_process(
    COMMAND bash ${SOURCE_DIR}/bench/run.sh --smoke --build-dir ${BUILD_DIR}
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  message("${_out}")
  if(_err)
    message("stderr:\n${_err}")
  endif()
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "bench/run.sh --smoke exited with ${_rc}")
  endif()
  set(_row "\n   [a-z0-9-]+ +[a-z?]+ +(ground|water|\\?) +")
  set(_num " +[0-9.]+ \\[[0-9.]+ \\.\\. [0-9.]+\\] +[0-9]+ \\[")
  foreach(_re
      "== 1\\. speed: 0\\.2 s trials"
      "${_row}off${_num}[^\n]* ok\n"
      "${_row}on${_num}[^\n]* ok\n"
      "logging overhead \\(per-pair wall on/off - 1\\): [^\n]*identical with and without --log: yes"
      "\n== log check \\(smoke\\)"
      "\nsmoke: ok")
    if(NOT _out MATCHES "${_re}")
      message(FATAL_ERROR "bench/run.sh --smoke: no line matching '${_re}'")
    endif()
  endforeach()
  return()
endif()

if(TARGET salamander-sim)
  add_test(NAME bench_smoke
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 300)
endif()
