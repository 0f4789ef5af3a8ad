add_test(NAME consumer_install_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(consumer_install_find_package PROPERTIES TIMEOUT 600 LABELS "install")
