# salamander-plot tests (docs/figures.md), label "figures". tests/plot/test_plot.py runs a trial
# to a log with salamander-sim, draws the figures with the build-tree salamander-plot
# (${SALAMANDER_PLOT_EXECUTABLE}, configured by tools/plot.cmake) and checks the PNGs,
# figures.json and the footfall stance fractions against values it computes from the log.
# The checker runs in the tool's interpreter with the build-tree package on PYTHONPATH; the tool
# runs without PYTHONPATH, so it must find the package relative to itself.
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
  set_tests_properties(plot_${_config} PROPERTIES
    LABELS figures TIMEOUT 300 ENVIRONMENT "${_sal_plot_env}")
endforeach()

add_test(NAME plot_bad_input
  COMMAND ${_sal_plot_py} ${_sal_plot_test} bad-input
          --plot ${SALAMANDER_PLOT_EXECUTABLE} --work ${_sal_plot_work}/bad_input)
set_tests_properties(plot_bad_input PROPERTIES
  LABELS figures TIMEOUT 120 ENVIRONMENT "${_sal_plot_env}")
