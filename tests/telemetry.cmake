# Telemetry tests (docs/telemetry.md): the C++ writer/reader and the Python reader.
salamander_test(test_telemetry SOURCES test_telemetry.cpp LIBS salamander_core LABELS telemetry)

# --- Python: salamander.log reads a log written by the C++ test ------------------------------
# Runs in SALAMANDER_PLOT_PYTHON (tools/plot.cmake): the venv that scripts/setup.sh makes
# (Debian's python3 --system-site-packages + PyPI's lcm wheel). Configure has already failed if
# that interpreter cannot import numpy, matplotlib and lcm, so a missing wheel is never a skip.
add_dependencies(test_telemetry salamander_lcmtypes_python)
separate_arguments(_sal_tel_py UNIX_COMMAND "${SALAMANDER_PLOT_PYTHON}")

set(_sal_fixture_log ${CMAKE_CURRENT_BINARY_DIR}/telemetry_out/python_fixture.lcmlog)
add_test(NAME telemetry_python_fixture_log
  COMMAND test_telemetry --gtest_filter=TelemetryPythonFixture.WriteLog)
set_tests_properties(telemetry_python_fixture_log PROPERTIES
  ENVIRONMENT SALAMANDER_TELEMETRY_FIXTURE_LOG=${_sal_fixture_log}
  FIXTURES_SETUP salamander_telemetry_log LABELS telemetry TIMEOUT 120)
add_test(NAME telemetry_python
  COMMAND ${_sal_tel_py} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_log.py ${_sal_fixture_log})
set_tests_properties(telemetry_python PROPERTIES
  ENVIRONMENT "PYTHONPATH=${SALAMANDER_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1"
  FIXTURES_REQUIRED salamander_telemetry_log LABELS "telemetry;python" TIMEOUT 300)
