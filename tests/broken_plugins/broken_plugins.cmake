# Broken controller plugins for test_plugin_host (included from tests/plugin_host.cmake).
# They land in ${CMAKE_CURRENT_BINARY_DIR}/broken, never in ${SALAMANDER_BUILD_PLUGIN_DIR}, and are
# not installed: they must never show up as known plugins.
# salamander_add_plugin() may keep file-scope state (e.g. its linker map): include it here too.
include(${PROJECT_SOURCE_DIR}/cmake/SalamanderPlugin.cmake)
set(SALAMANDER_BROKEN_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/broken)
set(SALAMANDER_BROKEN_PLUGINS
  no_entry wrong_abi short_struct create_fails params
  step_throws raw_throws step_error step_nan step_range step_count step_hangs telemetry_throws
  step_crash create_hangs huge_counts)
foreach(_p ${SALAMANDER_BROKEN_PLUGINS})
  salamander_add_plugin(broken_${_p}
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/${_p}.cpp
    NAME ${_p} NO_INSTALL OUTPUT_DIRECTORY ${SALAMANDER_BROKEN_PLUGIN_DIR})
  target_include_directories(broken_${_p} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  salamander_strict(broken_${_p})
endforeach()
