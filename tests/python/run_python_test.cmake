# cmake -DPYENV=<build>/pyenv -DPYTHONPATH=<dir> -DSCRIPT=<test.py> [-DARGS=a;b] -P run_python_test.cmake
# Runs a Python test in the build's venv. A missing venv or a failed `pip install lcm` is a
# test FAILURE (never a skip), quoting pyenv/pip-error.txt.
if(EXISTS ${PYENV}/pip-error.txt)
  file(READ ${PYENV}/pip-error.txt _err)
  message(FATAL_ERROR "The Python venv ${PYENV} is not usable:\n${_err}\n"
                      "Fix the cause, then rebuild (the build retries pip).")
endif()
if(NOT EXISTS ${PYENV}/bin/python)
  message(FATAL_ERROR "No Python venv at ${PYENV}: build the target salamander_pyenv "
                      "(built with test_telemetry) first.")
endif()
set(ENV{PYTHONPATH} ${PYTHONPATH})
set(ENV{PYTHONDONTWRITEBYTECODE} 1)
execute_process(COMMAND ${PYENV}/bin/python ${SCRIPT} ${ARGS} RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${SCRIPT} failed (${_rc})")
endif()
