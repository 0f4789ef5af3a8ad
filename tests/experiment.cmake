# salamander-experiment tests (tools/experiment/salamander-experiment.in), label "experiment".
# tests/experiment/test_experiment.py drives the build-tree tool
# (${CMAKE_BINARY_DIR}/tools/salamander-experiment, configured by tools/experiment.cmake) in the
# interpreter of the figures tests (SALAMANDER_PLOT_PYTHON); the tool runs under its own #! line.
# Every run passes --no-write-back and writes only below ${_sal_exp_work}: no test can change the
# source tree's config/trials/ (the turning experiment is never run here; write_back() itself is
# tested on a copy of a config).
#   experiment_jobs_equal_serial  gaits --quick --duration 2 with --jobs 1 and --jobs 2: identical
#                                 results.json, trial summaries (but real_time_factor) and logs
#   experiment_signals            SIGINT and SIGTERM after the first finished trial: exit 130 / 143,
#                                 finished trials kept and listed, report says interrupted
#   experiment_bad_input          unknown NAME, --jobs 0, bad --duration, unwritable --out: exit 1
#   experiment_write_back         write_back() on a copy; --no-write-back writes nothing
separate_arguments(_sal_exp_py UNIX_COMMAND "${SALAMANDER_PLOT_PYTHON}")
set(_sal_exp_test ${CMAKE_CURRENT_SOURCE_DIR}/experiment/test_experiment.py)
set(_sal_exp_tool ${CMAKE_BINARY_DIR}/tools/salamander-experiment)
set(_sal_exp_work ${CMAKE_CURRENT_BINARY_DIR}/experiment_out)
foreach(_mode jobs_equal_serial signals bad_input write_back)
  add_test(NAME experiment_${_mode}
    COMMAND ${_sal_exp_py} ${_sal_exp_test} ${_mode} --tool ${_sal_exp_tool}
            --config-dir ${PROJECT_SOURCE_DIR}/config --work ${_sal_exp_work}/${_mode})
  set_tests_properties(experiment_${_mode} PROPERTIES
    LABELS experiment TIMEOUT 600 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endforeach()
# jobs_equal_serial and signals run simulated trials: measured 29 s and 24 s wall on a loaded
# 2-core box (2026-12-12), under the 60 s of label "slow".
