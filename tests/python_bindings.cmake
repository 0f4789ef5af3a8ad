# The Python bindings (python/src/core.cpp, salamander.Trial): pytest through ctest, in the venv
# of scripts/setup.sh (SALAMANDER_PLOT_PYTHON). A missing pytest or numpy fails the test, never
# skips it. Not in the sanitizer tree, where the module is not built (python/CMakeLists.txt).
if(TARGET salamander_python)
  separate_arguments(_sal_bind_py UNIX_COMMAND "${SALAMANDER_PLOT_PYTHON}")
  execute_process(COMMAND ${_sal_bind_py} -c "import pytest, gymnasium, numpy"
                  RESULT_VARIABLE _sal_bind_rc ERROR_VARIABLE _sal_bind_err)
  if(NOT _sal_bind_rc EQUAL 0)
    message(FATAL_ERROR "salamander: the Python binding tests need pytest, gymnasium and numpy in "
                        "${SALAMANDER_PLOT_PYTHON}: ${_sal_bind_err} Run `bash scripts/setup.sh`.")
  endif()
  add_test(NAME python_bindings
    COMMAND ${_sal_bind_py} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_bindings.py
            ${CMAKE_CURRENT_SOURCE_DIR}/python/test_gym.py ${CMAKE_CURRENT_SOURCE_DIR}/python/test_manifest.py)
  set_tests_properties(python_bindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=${SALAMANDER_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;SALAMANDER_SIM=$<TARGET_FILE:salamander-sim>;SALAMANDER_ANALYZE=$<TARGET_FILE:salamander-analyze>;SALAMANDER_SOURCE_CONFIG=${PROJECT_SOURCE_DIR}/config;SALAMANDER_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/python_bindings_out"
    LABELS "python;processes" TIMEOUT 600)
endif()
if(TARGET salamander_python)
  add_test(NAME python_docs
    COMMAND ${_sal_bind_py} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_doc_examples.py
            ${PROJECT_SOURCE_DIR}/docs/python.md ${PROJECT_SOURCE_DIR}/README.md)
  set_tests_properties(python_docs PROPERTIES
    ENVIRONMENT "PYTHONPATH=${SALAMANDER_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1"
    LABELS "python;processes" TIMEOUT 600)
endif()
