# Broken controller plugins for test_plugin_host (included from tests/plugin_host.cmake).
# They land in ${CMAKE_CURRENT_BINARY_DIR}/broken, never in ${SALAMANDER_BUILD_PLUGIN_DIR}, and are
# not installed: they must never show up as known plugins.
# salamander_add_plugin() may keep file-scope state (e.g. its linker map): include it here too.
include(${PROJECT_SOURCE_DIR}/cmake/SalamanderPlugin.cmake)
set(SALAMANDER_BROKEN_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/broken)
set(SALAMANDER_BROKEN_PLUGINS
  no_entry wrong_abi short_struct create_fails params
  step_throws raw_throws step_error step_nan step_range step_count step_hangs telemetry_throws
  step_crash create_hangs huge_counts huge_state abi1)
foreach(_p ${SALAMANDER_BROKEN_PLUGINS})
  salamander_add_plugin(broken_${_p}
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/${_p}.cpp
    NAME ${_p} NO_INSTALL OUTPUT_DIRECTORY ${SALAMANDER_BROKEN_PLUGIN_DIR})
  target_include_directories(broken_${_p} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  salamander_strict(broken_${_p})
endforeach()

# Malformed parameter declarations (issue 13): one source, one variant per define, each its own
# plugin (param_min_gt_max.so, ...). And a plugin whose texts carry escape sequences.
set(SALAMANDER_BAD_PARAM_PLUGINS
  param_min_gt_max param_duplicate param_bad_type param_bad_name param_empty_name param_null_name
  param_nan_range param_null_default param_too_many)
foreach(_p ${SALAMANDER_BAD_PARAM_PLUGINS})
  string(TOUPPER ${_p} _define)
  string(REPLACE "PARAM_" "BAD_PARAM_" _define ${_define})
  salamander_add_plugin(broken_${_p}
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/bad_params.cpp
    NAME ${_p} NO_INSTALL OUTPUT_DIRECTORY ${SALAMANDER_BROKEN_PLUGIN_DIR})
  target_include_directories(broken_${_p} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  target_compile_definitions(broken_${_p} PRIVATE ${_define})
  salamander_strict(broken_${_p})
endforeach()
salamander_add_plugin(broken_escape_text
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/escape_text.cpp
  NAME escape_text NO_INSTALL OUTPUT_DIRECTORY ${SALAMANDER_BROKEN_PLUGIN_DIR})
target_include_directories(broken_escape_text PRIVATE ${CMAKE_CURRENT_LIST_DIR})
salamander_strict(broken_escape_text)
list(APPEND SALAMANDER_BROKEN_PLUGINS ${SALAMANDER_BAD_PARAM_PLUGINS} escape_text)
