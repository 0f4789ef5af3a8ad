# salamander-plot (docs/figures.md): a Python 3 script, not compiled. configure_file writes two
# copies of tools/salamander-plot:
#   build tree  ${CMAKE_BINARY_DIR}/tools/salamander-plot, importing the `salamander` package
#               from ${SALAMANDER_PYTHON_DIR} (built by the target salamander_lcmtypes_python);
#   installed   <prefix>/bin/salamander-plot, importing it from SALAMANDER_PYTHON_INSTALL_DIR
#               (relative to the script's own folder, so the prefix can move).
# Either copy falls back to PYTHONPATH when its folder holds no salamander/log.py. Both run
# salamander-analyze (beside the script, else the build tree's) for the metrics they draw.
#
# The interpreter (#! line) is SALAMANDER_PLOT_PYTHON: by default the venv that
# scripts/setup.sh makes (Debian's python3 --system-site-packages for numpy/matplotlib, plus
# PyPI's lcm wheel) at SALAMANDER_VENV_DIR = $SALAMANDER_VENV or
# ~/.local/share/salamander/venv. The same interpreter runs the figures and Python telemetry
# tests; with tests on, configure fails unless it imports numpy, matplotlib and lcm.EventLog.
if(DEFINED ENV{SALAMANDER_VENV} AND NOT "$ENV{SALAMANDER_VENV}" STREQUAL "")
  set(_sal_venv_default $ENV{SALAMANDER_VENV})
else()
  set(_sal_venv_default $ENV{HOME}/.local/share/salamander/venv)
endif()
set(SALAMANDER_VENV_DIR ${_sal_venv_default} CACHE PATH
    "The Python venv made by scripts/setup.sh (default of SALAMANDER_PLOT_PYTHON)")
# Build trees configured before the venv existed cached Debian's interpreter (the old default):
# forget that value once, so the venv is picked up. An explicit -DSALAMANDER_PLOT_PYTHON wins.
if(NOT SALAMANDER_PLOT_PYTHON_SCHEME EQUAL 2 AND
   ("${SALAMANDER_PLOT_PYTHON}" STREQUAL "/usr/bin/python3" OR
    "${SALAMANDER_PLOT_PYTHON}" STREQUAL "/usr/bin/env python3"))
  unset(SALAMANDER_PLOT_PYTHON CACHE)
endif()
set(SALAMANDER_PLOT_PYTHON_SCHEME 2 CACHE INTERNAL "SALAMANDER_PLOT_PYTHON defaults to the venv")
if(EXISTS ${SALAMANDER_VENV_DIR}/bin/python)
  set(_sal_plot_python_default ${SALAMANDER_VENV_DIR}/bin/python)
else()
  set(_sal_plot_python_default "")
endif()
set(SALAMANDER_PLOT_PYTHON "${_sal_plot_python_default}" CACHE STRING
    "Interpreter line (#!) of salamander-plot and the Python of the figures/telemetry tests: a Python 3 with numpy, matplotlib and PyPI's lcm (default: the venv of scripts/setup.sh)")

set(_sal_plot_how "Run `bash scripts/setup.sh` (it creates the venv ${SALAMANDER_VENV_DIR}: \
/usr/bin/python3 -m venv --system-site-packages, then pip install lcm) and configure again, or \
pass -DSALAMANDER_PLOT_PYTHON=/path/to/python (a Python 3 with numpy, matplotlib and lcm).")
set(SALAMANDER_PLOT_PYTHON_OK FALSE)
if("${SALAMANDER_PLOT_PYTHON}" STREQUAL "")
  set(_sal_plot_problem "no venv at ${SALAMANDER_VENV_DIR} and SALAMANDER_PLOT_PYTHON is not set")
else()
  separate_arguments(_sal_plot_py_cmd UNIX_COMMAND "${SALAMANDER_PLOT_PYTHON}")
  execute_process(COMMAND ${_sal_plot_py_cmd} -c
                  "import numpy, matplotlib, lcm; lcm.EventLog; print(lcm.__file__)"
    RESULT_VARIABLE _sal_plot_rc OUTPUT_VARIABLE _sal_plot_out ERROR_VARIABLE _sal_plot_err
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_sal_plot_rc EQUAL 0)
    set(SALAMANDER_PLOT_PYTHON_OK TRUE)
    message(STATUS "salamander: Python of salamander-plot and the Python tests: "
                   "${SALAMANDER_PLOT_PYTHON} (lcm: ${_sal_plot_out})")
  else()
    string(STRIP "${_sal_plot_err}" _sal_plot_err)
    set(_sal_plot_problem "SALAMANDER_PLOT_PYTHON=${SALAMANDER_PLOT_PYTHON} cannot import numpy, \
matplotlib and lcm (${_sal_plot_rc}): ${_sal_plot_err}")
  endif()
endif()
if(NOT SALAMANDER_PLOT_PYTHON_OK)
  if(SALAMANDER_BUILD_TESTS)
    message(FATAL_ERROR "salamander: the figures and Python telemetry tests need a Python with "
                        "numpy, matplotlib and PyPI's lcm: ${_sal_plot_problem}. ${_sal_plot_how}")
  endif()
  message(WARNING "salamander: salamander-plot will not run: ${_sal_plot_problem}. ${_sal_plot_how}")
  if("${SALAMANDER_PLOT_PYTHON}" STREQUAL "")
    set(SALAMANDER_PLOT_PYTHON "/usr/bin/env python3")  # for the #! line only
  endif()
endif()

set(_sal_plot_src ${CMAKE_CURRENT_SOURCE_DIR}/salamander-plot)
set(SALAMANDER_PLOT_EXECUTABLE ${CMAKE_CURRENT_BINARY_DIR}/salamander-plot CACHE INTERNAL
    "Build-tree salamander-plot script")

# Build tree: the absolute build-tree package folder, and the build tree's salamander-analyze
# (which is also beside the script: both are in ${CMAKE_CURRENT_BINARY_DIR}).
set(SALAMANDER_PLOT_PACKAGE_DIR ${SALAMANDER_PYTHON_DIR})
set(SALAMANDER_PLOT_ANALYZE ${CMAKE_CURRENT_BINARY_DIR}/salamander-analyze)
configure_file(${_sal_plot_src} ${SALAMANDER_PLOT_EXECUTABLE} @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                   WORLD_READ WORLD_EXECUTE)

# Installed: the package folder relative to bin/ (absolute if SALAMANDER_PYTHON_INSTALL_DIR is).
if(IS_ABSOLUTE "${SALAMANDER_PYTHON_INSTALL_DIR}")
  set(SALAMANDER_PLOT_PACKAGE_DIR ${SALAMANDER_PYTHON_INSTALL_DIR})
elseif(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  set(SALAMANDER_PLOT_PACKAGE_DIR ${CMAKE_INSTALL_PREFIX}/${SALAMANDER_PYTHON_INSTALL_DIR})
else()
  file(RELATIVE_PATH SALAMANDER_PLOT_PACKAGE_DIR
       /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${SALAMANDER_PYTHON_INSTALL_DIR})
endif()
set(SALAMANDER_PLOT_ANALYZE "")  # installed: only bin/salamander-analyze, beside the script
configure_file(${_sal_plot_src} ${CMAKE_CURRENT_BINARY_DIR}/install/salamander-plot @ONLY)
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/install/salamander-plot
  DESTINATION ${CMAKE_INSTALL_BINDIR})
unset(SALAMANDER_PLOT_PACKAGE_DIR)
unset(SALAMANDER_PLOT_ANALYZE)
