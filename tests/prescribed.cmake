# Tests of the prescribed and tonic controller plugins (plugins/prescribed, plugins/tonic).
# Included by tests/CMakeLists.txt.
#  test_prescribed            : GoogleTest; links the two static cores only (no Simbody), loads the
#                               built prescribed.so / tonic.so through the C ABI, and checks the
#                               trial files config/trials/*.yaml that use these plugins.
#  prescribed_plugin_exports  : nm -D --defined-only must list only salamander_plugin_entry.
if(TARGET salamander_prescribed_core AND TARGET prescribed AND TARGET salamander_tonic_core AND TARGET tonic)
  salamander_test(test_prescribed
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_prescribed.cpp
            ${CMAKE_CURRENT_LIST_DIR}/test_prescribed_plugin.cpp
            ${CMAKE_CURRENT_LIST_DIR}/test_prescribed_trials.cpp
    LIBS salamander_prescribed_core salamander_tonic_core yaml-cpp ${CMAKE_DL_LIBS}
    LABELS prescribed)
  target_compile_definitions(test_prescribed PRIVATE
    PRESCRIBED_PLUGIN_PATH="$<TARGET_FILE:prescribed>"
    TONIC_PLUGIN_PATH="$<TARGET_FILE:tonic>")
  add_dependencies(test_prescribed prescribed tonic)

  foreach(_p prescribed tonic)
    add_test(NAME ${_p}_plugin_exports
      COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DPLUGIN=$<TARGET_FILE:${_p}>
              -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_exports.cmake)
    set_tests_properties(${_p}_plugin_exports PROPERTIES LABELS prescribed TIMEOUT 60)
  endforeach()
endif()
