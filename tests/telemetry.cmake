# Telemetry tests (docs/telemetry.md): the C++ writer/reader and the Python reader.
salamander_test(test_telemetry SOURCES test_telemetry.cpp LIBS salamander_core LABELS telemetry)

# --- Python: salamander.log reads a log written by the C++ test ------------------------------
# build/pyenv: a venv of Debian's python3 (--system-site-packages for python3-numpy) with the
# PyPI `lcm` wheel. Created at build time (with test_telemetry); a pip failure does not break the
# build but makes the telemetry_python test FAIL, quoting the pip output.
set(SALAMANDER_PYENV_BASE_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python from which build/pyenv (telemetry Python test) is created")
set(SALAMANDER_PYENV_DIR ${CMAKE_BINARY_DIR}/pyenv)
set(_sal_pyenv_stamp ${SALAMANDER_PYENV_DIR}/salamander-pyenv.stamp)
add_custom_command(OUTPUT ${_sal_pyenv_stamp}
  COMMAND ${CMAKE_COMMAND} -DBASE_PYTHON=${SALAMANDER_PYENV_BASE_PYTHON}
          -DPYENV=${SALAMANDER_PYENV_DIR} -DSTAMP=${_sal_pyenv_stamp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/python/make_pyenv.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/make_pyenv.cmake
  COMMENT "Python venv ${SALAMANDER_PYENV_DIR} (venv --system-site-packages + pip install lcm)"
  VERBATIM)
add_custom_target(salamander_pyenv DEPENDS ${_sal_pyenv_stamp})
add_dependencies(test_telemetry salamander_pyenv salamander_lcmtypes_python)

set(_sal_fixture_log ${CMAKE_CURRENT_BINARY_DIR}/telemetry_out/python_fixture.lcmlog)
add_test(NAME telemetry_python_fixture_log
  COMMAND test_telemetry --gtest_filter=TelemetryPythonFixture.WriteLog)
set_tests_properties(telemetry_python_fixture_log PROPERTIES
  ENVIRONMENT SALAMANDER_TELEMETRY_FIXTURE_LOG=${_sal_fixture_log}
  FIXTURES_SETUP salamander_telemetry_log LABELS telemetry TIMEOUT 120)
add_test(NAME telemetry_python
  COMMAND ${CMAKE_COMMAND} -DPYENV=${SALAMANDER_PYENV_DIR} -DPYTHONPATH=${SALAMANDER_PYTHON_DIR}
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/python/test_log.py -DARGS=${_sal_fixture_log}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/python/run_python_test.cmake)
set_tests_properties(telemetry_python PROPERTIES
  FIXTURES_REQUIRED salamander_telemetry_log LABELS "telemetry;python" TIMEOUT 300)
