# cmake -DNM=<nm> -DPLUGIN=<plugin.so> -P check_plugin_exports.cmake
# Passes when the plugin's dynamic symbol table defines exactly salamander_plugin_entry and
# needs no SUNDIALS symbol from outside (a static copy, as in cpg, must be bound internally).
if(NOT NM OR NOT PLUGIN)
  message(FATAL_ERROR "usage: cmake -DNM=<nm> -DPLUGIN=<plugin.so> -P check_plugin_exports.cmake")
endif()
execute_process(COMMAND ${NM} -D --defined-only ${PLUGIN}
  OUTPUT_VARIABLE defined RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} -D --defined-only ${PLUGIN} failed (${rc}): ${err}")
endif()
message(STATUS "nm -D --defined-only ${PLUGIN}:\n${defined}")
string(REGEX REPLACE "\n$" "" defined "${defined}")
string(REPLACE "\n" ";" lines "${defined}")
set(names "")
foreach(line IN LISTS lines)
  if(line MATCHES "([^ \t]+)$")
    list(APPEND names "${CMAKE_MATCH_1}")
  endif()
endforeach()
if(NOT names STREQUAL "salamander_plugin_entry")
  message(FATAL_ERROR "${PLUGIN} must export exactly salamander_plugin_entry, found: ${names}")
endif()
execute_process(COMMAND ${NM} -D --undefined-only ${PLUGIN}
  OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
if(undefined MATCHES "(N_V|CVode|SUN|sundials)[A-Za-z_]*")
  message(FATAL_ERROR "${PLUGIN} imports SUNDIALS symbol ${CMAKE_MATCH_0}; it must use its own copy")
endif()
message(STATUS "OK: ${PLUGIN} exports only salamander_plugin_entry and imports no SUNDIALS symbol")
