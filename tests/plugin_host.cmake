# Plugin host tests (DESIGN 10b): broken plugins rejected with clear errors, a failing controller
# stopping the trial (RunTrial and salamander-sim) with the samples kept. Included by
# tests/CMakeLists.txt.
include(${CMAKE_CURRENT_LIST_DIR}/broken_plugins/broken_plugins.cmake)

if(TARGET salamander-sim)
  salamander_test(test_plugin_host
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_plugin_host.cpp
    LIBS salamander::salamander
    LABELS plugin_host
    TIMEOUT 300)
  target_compile_definitions(test_plugin_host PRIVATE
    SALAMANDER_BROKEN_PLUGIN_DIR="${SALAMANDER_BROKEN_PLUGIN_DIR}"
    SALAMANDER_BUILD_PLUGIN_DIR="${SALAMANDER_BUILD_PLUGIN_DIR}"
    SALAMANDER_SIM_EXE="$<TARGET_FILE:salamander-sim>"
    SALAMANDER_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin_host_out")
  foreach(_p ${SALAMANDER_BROKEN_PLUGINS})
    add_dependencies(test_plugin_host broken_${_p})
  endforeach()
  # The known plugins (cpg, prescribed, tonic) must be built: the name lookup lists them.
  add_dependencies(test_plugin_host salamander-sim salamander_plugins)

  # Issue 13, plugin lookup and plugin text: relative paths in configs and on the command line,
  # bare names never from the current directory, SALAMANDER_PLUGIN_PATH, declaration checks,
  # escaped plugin strings.
  salamander_test(test_plugin_lookup
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_plugin_lookup.cpp
    LIBS salamander::salamander
    LABELS plugin_host
    TIMEOUT 300)
  target_compile_definitions(test_plugin_lookup PRIVATE
    SALAMANDER_BROKEN_PLUGIN_DIR="${SALAMANDER_BROKEN_PLUGIN_DIR}"
    SALAMANDER_BUILD_PLUGIN_DIR="${SALAMANDER_BUILD_PLUGIN_DIR}"
    SALAMANDER_SIM_EXE="$<TARGET_FILE:salamander-sim>"
    SALAMANDER_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin_lookup_out")
  foreach(_p ${SALAMANDER_BROKEN_PLUGINS})
    add_dependencies(test_plugin_lookup broken_${_p})
  endforeach()
  add_dependencies(test_plugin_lookup salamander-sim salamander_plugins)
endif()
