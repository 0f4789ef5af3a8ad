add_test(NAME consumer_install_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(consumer_install_find_package PROPERTIES TIMEOUT 600 LABELS "install")
if(TARGET salamander_python)
  # The installed Python package is tried too, with the venv's interpreter.
  set_tests_properties(consumer_install_find_package PROPERTIES
    ENVIRONMENT "SALAMANDER_TEST_PYTHON=${SALAMANDER_PLOT_PYTHON}")
endif()
