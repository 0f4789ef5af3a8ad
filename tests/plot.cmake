# salamander-plot tests (docs/figures.md), label "figures". tests/plot/test_plot.py runs a trial
# to a log with salamander-sim (or writes a synthetic log of known content with
# tests/plot/make_synthetic_log.py), draws the figures with the build-tree salamander-plot
# (${SALAMANDER_PLOT_EXECUTABLE}, configured by tools/plot.cmake) and checks the PNGs, the data
# files beside them, figures.json, and that the footfall numbers are salamander-analyze's.
# The checker runs in the tool's interpreter (SALAMANDER_PLOT_PYTHON, the venv of
# scripts/setup.sh with the lcm wheel; configure fails without it) with the build-tree package
# on PYTHONPATH; the tool runs without PYTHONPATH, so it must find the package relative to itself.
separate_arguments(_sal_plot_py UNIX_COMMAND "${SALAMANDER_PLOT_PYTHON}")
set(_sal_plot_test ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_plot.py)
set(_sal_plot_work ${CMAKE_CURRENT_BINARY_DIR}/plot_out)
set(_sal_plot_env PYTHONPATH=${SALAMANDER_PYTHON_DIR} PYTHONDONTWRITEBYTECODE=1
    MPLCONFIGDIR=${_sal_plot_work}/mplconfig)

# plot_<name>: config, simulated seconds. A moving trial may diverge (exit 2): its log still
# holds the trial up to that point, and the figures are drawn from it.
set(_sal_plot_trials "standing:1" "cpg-walking:2" "cpg-swimming:2")
foreach(_name walking trotting swimming)  # prescribed-plugin trials, when present
  if(EXISTS ${PROJECT_SOURCE_DIR}/config/trials/${_name}.yaml)
    list(APPEND _sal_plot_trials "${_name}:2")
  endif()
endforeach()
foreach(_trial ${_sal_plot_trials})
  string(REPLACE ":" ";" _trial ${_trial})
  list(GET _trial 0 _config)
  list(GET _trial 1 _duration)
  add_test(NAME plot_${_config}
    COMMAND ${_sal_plot_py} ${_sal_plot_test} trial
            --plot ${SALAMANDER_PLOT_EXECUTABLE}
            --sim $<TARGET_FILE:salamander-sim> --analyze $<TARGET_FILE:salamander-analyze>
            --config ${_config} --duration ${_duration} --work ${_sal_plot_work}/${_config})
  # The ground gaits' 2 s trials take ~30 s each in Release: "slow" keeps them out of the
  # sanitizer suite (the figures code is Python; the trial is run under asan by other tests).
  set(_labels figures)
  if(_config MATCHES "^(walking|trotting|cpg-walking)$")
    list(APPEND _labels slow)
  endif()
  set_tests_properties(plot_${_config} PROPERTIES
    LABELS "${_labels}" TIMEOUT 300 ENVIRONMENT "${_sal_plot_env}")
endforeach()

add_test(NAME plot_bad_input
  COMMAND ${_sal_plot_py} ${_sal_plot_test} bad-input
          --plot ${SALAMANDER_PLOT_EXECUTABLE} --analyze $<TARGET_FILE:salamander-analyze>
          --work ${_sal_plot_work}/bad_input)
set_tests_properties(plot_bad_input PROPERTIES
  LABELS figures TIMEOUT 120 ENVIRONMENT "${_sal_plot_env}")

# plot_synthetic: a log of known content (every foot down 75 % of each 0.5 s cycle, the head
# travelling 0.1 m in a straight line) through salamander-analyze --json and salamander-plot.
add_test(NAME plot_synthetic
  COMMAND ${_sal_plot_py} ${_sal_plot_test} synthetic
          --plot ${SALAMANDER_PLOT_EXECUTABLE} --analyze $<TARGET_FILE:salamander-analyze>
          --work ${_sal_plot_work}/synthetic)
set_tests_properties(plot_synthetic PROPERTIES
  LABELS figures TIMEOUT 300 ENVIRONMENT "${_sal_plot_env}")
