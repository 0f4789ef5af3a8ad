# salamander-experiment tests (tools/experiment/salamander-experiment.in), label "experiment".
# tests/experiment/test_experiment.py drives the build-tree tool
# (${CMAKE_BINARY_DIR}/tools/salamander-experiment, configured by tools/experiment.cmake) in the
# interpreter of the figures tests (SALAMANDER_PLOT_PYTHON); the tool runs under its own #! line.
# Runs write only below ${_sal_exp_work}: no test can change the source tree's config/trials/
# (write-back is off by default; the turning experiment is never run here; write_back() and the
# --write-back flag are tested on a copy of a config).
#   experiment_jobs_equal_serial  gaits --quick --duration 2 with --jobs 1 and --jobs 2: identical
#                                 results.json, trial summaries (but real_time_factor) and logs
#   experiment_signals            SIGINT and SIGTERM after the first finished trial: exit 130 / 143,
#                                 finished trials kept and listed, report says interrupted
#   experiment_bad_input          unknown NAME, --jobs 0, bad --duration, unwritable --out: exit 1
#   experiment_write_back         write_back() on a copy; nothing written by default or with
#                                 --no-write-back (a no-op), the copy written with --write-back
#   experiment_cut_short          swim_turn --quick (3 s of a 4 s stimulation): the turn claim is
#                                 not measured with its reason; speed and status still judged
#   experiment_timeout            a trial stuck in the step_hangs plugin is killed at --trial-timeout
#                                 and recorded as timed_out; the batch goes on; a trial with no
#                                 complete cycle reports its missing metrics (1 s trials)
separate_arguments(_sal_exp_py UNIX_COMMAND "${SALAMANDER_PLOT_PYTHON}")
set(_sal_exp_test ${CMAKE_CURRENT_SOURCE_DIR}/experiment/test_experiment.py)
set(_sal_exp_tool ${CMAKE_BINARY_DIR}/tools/salamander-experiment)
set(_sal_exp_work ${CMAKE_CURRENT_BINARY_DIR}/experiment_out)
foreach(_mode jobs_equal_serial signals bad_input write_back timeout cut_short)
  add_test(NAME experiment_${_mode}
    COMMAND ${_sal_exp_py} ${_sal_exp_test} ${_mode} --tool ${_sal_exp_tool}
            --config-dir ${PROJECT_SOURCE_DIR}/config --work ${_sal_exp_work}/${_mode}
            --sim $<TARGET_FILE:salamander-sim>
            --hang-plugin $<TARGET_FILE:broken_step_hangs>)
  set(_labels experiment)
  if(_mode MATCHES "^(jobs_equal_serial|signals)$")
    list(APPEND _labels slow)  # whole simulated trials: 65-80 s in Release, 90-100 s under asan
  endif()
  set_tests_properties(experiment_${_mode} PROPERTIES
    LABELS "${_labels}" TIMEOUT 600 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endforeach()
