# Damaged logs (docs/telemetry.md, "Corrupt and cut-short logs"): the framing check shared by
# the C++ reader (CheckLogFraming, ReadLog, salamander-analyze) and the Python one
# (salamander.log.check_framing, read), label "telemetry".
#   Log*.*                     test_log_framing: hand-made damage, every truncation, corrupt counts
#   log_fuzz_fixture_log       a real log: salamander-sim --config standing --duration 0.2 --log
#   log_fuzz_in_process        10^4 truncations and byte flips through CheckLogFraming + ReadLog
#                              in one process (fixed seed, 5 s limit per case; label fuzz_log)
#   log_framing_cross_check    C++ and Python checkers print the same verdict and message for
#                              hand-made damaged files and 200 fuzz cases (label python)
#   log_fuzz_processes         200 cases through salamander-analyze and python -m salamander.log as
#                              processes: exit 0/1 only, never a signal (labels fuzz_log, python)
# Label fuzz_log is not excluded by the asan preset: the sanitizers are where a reader's memory
# error would show, and the in-process fuzzer runs the same reader code there. The 400 processes
# of log_fuzz_processes (label processes) run in the Release suite only. Measured (Release, shared 2 cores):
# see docs/telemetry.md.
salamander_test(test_log_framing SOURCES test_log_framing.cpp LIBS salamander_core LABELS telemetry)

add_executable(salamander-log-check log_check.cpp)
target_link_libraries(salamander-log-check PRIVATE salamander_core)
salamander_strict(salamander-log-check)

add_executable(test_log_fuzz test_log_fuzz.cpp)
target_link_libraries(test_log_fuzz PRIVATE GTest::gtest GTest::gtest_main salamander_core Threads::Threads)
target_compile_definitions(test_log_fuzz PRIVATE SALAMANDER_BINARY_DIR="${PROJECT_BINARY_DIR}")
salamander_strict(test_log_fuzz)

if(TARGET salamander-sim AND TARGET salamander-analyze)
  set(_sal_fuzz_dir ${CMAKE_CURRENT_BINARY_DIR}/log_fuzz_out)
  set(_sal_fuzz_log ${_sal_fuzz_dir}/standing.lcmlog)
  add_dependencies(test_log_fuzz salamander-sim salamander-analyze salamander-log-check
    salamander_plugins salamander_lcmtypes_python)
  add_test(NAME log_fuzz_fixture_log
    COMMAND $<TARGET_FILE:salamander-sim> --config standing --duration 0.2 --quiet --log ${_sal_fuzz_log})
  set_tests_properties(log_fuzz_fixture_log PROPERTIES
    FIXTURES_SETUP salamander_fuzz_log LABELS telemetry TIMEOUT 120)
  file(MAKE_DIRECTORY ${_sal_fuzz_dir})

  add_test(NAME log_fuzz_in_process COMMAND test_log_fuzz)
  set_tests_properties(log_fuzz_in_process PROPERTIES
    ENVIRONMENT "SALAMANDER_LOG_FUZZ_LOG=${_sal_fuzz_log};SALAMANDER_LOG_FUZZ_CASES=10000"
    FIXTURES_REQUIRED salamander_fuzz_log LABELS "telemetry;fuzz_log" TIMEOUT 600)

  separate_arguments(_sal_fuzz_py UNIX_COMMAND "${SALAMANDER_PLOT_PYTHON}")
  foreach(_mode cross_check processes)
    if(_mode STREQUAL "cross_check")
      set(_name log_framing_cross_check)
      set(_labels "telemetry;python")
    else()
      set(_name log_fuzz_processes)
      set(_labels "telemetry;python;fuzz_log;processes")
    endif()
    add_test(NAME ${_name}
      COMMAND ${_sal_fuzz_py} ${CMAKE_CURRENT_SOURCE_DIR}/log_fuzz/test_log_processes.py ${_mode}
              --log ${_sal_fuzz_log} --analyze $<TARGET_FILE:salamander-analyze>
              --check $<TARGET_FILE:salamander-log-check> --work ${_sal_fuzz_dir}/${_mode} --cases 200)
    set_tests_properties(${_name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${SALAMANDER_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1"
      FIXTURES_REQUIRED salamander_fuzz_log LABELS "${_labels}" TIMEOUT 600)
  endforeach()
endif()
