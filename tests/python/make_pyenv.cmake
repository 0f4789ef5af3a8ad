# cmake -DBASE_PYTHON=/usr/bin/python3 -DPYENV=<build>/pyenv -DSTAMP=<file> -P make_pyenv.cmake
# Creates the Python venv used by the telemetry Python test: --system-site-packages (Debian's
# python3-numpy) + `pip install lcm` (no python3-lcm in Debian). Never fails the build: on a pip
# failure it writes <pyenv>/pip-error.txt (the telemetry_python test then FAILS, quoting it)
# and leaves no stamp, so the next build retries.
foreach(_v BASE_PYTHON PYENV STAMP)
  if(NOT ${_v})
    message(FATAL_ERROR "make_pyenv.cmake: -D${_v}=... is required")
  endif()
endforeach()
set(_err ${PYENV}/pip-error.txt)
file(REMOVE ${_err} ${STAMP})

if(NOT EXISTS ${PYENV}/bin/python)
  execute_process(COMMAND ${BASE_PYTHON} -m venv --system-site-packages ${PYENV}
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    file(MAKE_DIRECTORY ${PYENV})
    file(WRITE ${_err} "'${BASE_PYTHON} -m venv --system-site-packages ${PYENV}' failed (${_rc}):\n${_out}")
    message(WARNING "salamander: creating the venv ${PYENV} failed; see ${_err}")
    return()
  endif()
endif()

execute_process(COMMAND ${PYENV}/bin/python -c "import lcm; lcm.EventLog"
  RESULT_VARIABLE _have OUTPUT_QUIET ERROR_QUIET)
if(NOT _have EQUAL 0)
  execute_process(COMMAND ${PYENV}/bin/python -m pip install --disable-pip-version-check
                          --retries 2 --timeout 15 lcm
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    file(WRITE ${_err} "'${PYENV}/bin/python -m pip install lcm' failed (${_rc}):\n${_out}")
    message(WARNING "salamander: pip install lcm into ${PYENV} failed; see ${_err}")
    return()
  endif()
endif()
execute_process(COMMAND ${PYENV}/bin/python -c "import numpy, lcm; print(lcm.__file__)"
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
if(NOT _rc EQUAL 0)
  file(WRITE ${_err} "${PYENV}/bin/python cannot import numpy and lcm:\n${_out}")
  message(WARNING "salamander: ${PYENV} cannot import numpy and lcm; see ${_err}")
  return()
endif()
file(WRITE ${STAMP} "${_out}")
