find_package(GTest REQUIRED)
include(GoogleTest)

# salamander_test(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s] [FILTER gtest-filter])
# Each test file is a GoogleTest binary; its cases are discovered into ctest (only those FILTER
# matches, if given: the others are for the caller to add, e.g. several cases in one process).
function(salamander_test name)
  cmake_parse_arguments(T "" "TIMEOUT;FILTER" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    SALAMANDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SALAMANDER_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SALAMANDER_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  salamander_strict(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set(_filter)
  if(T_FILTER)
    set(_filter TEST_FILTER "${T_FILTER}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${_filter} TEST_LIST ${name}_TESTS
    PROPERTIES TIMEOUT ${T_TIMEOUT})
  # Labels are set by a ctest include file that runs after the discovered list: passed through
  # gtest_discover_tests' PROPERTIES, a list of labels lost all but its first ("cpg;slow" became
  # LABELS cpg, and "slow" never excluded anything).
  if(T_LABELS)
    set(_labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${_labels_file}
      "if(DEFINED ${name}_TESTS)\n"
      "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_file})
  endif()
endfunction()

file(GLOB _test_cmake CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(_f ${_test_cmake})
  include(${_f})
endforeach()
