# Tests of the cpg controller plugin (plugins/cpg). Included by tests/CMakeLists.txt.
#  test_cpg           : GoogleTest; links salamander_cpg_core only (no Simbody) and dlopen()s the
#                       built cpg.so through the C ABI.
#  cpg_plugin_exports : nm -D --defined-only cpg.so must list only salamander_plugin_entry.
if(TARGET salamander_cpg_core AND TARGET cpg)
  salamander_test(test_cpg
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_cpg_network.cpp
            ${CMAKE_CURRENT_LIST_DIR}/test_cpg_controller.cpp
            ${CMAKE_CURRENT_LIST_DIR}/test_cpg_plugin.cpp
    LIBS salamander_cpg_core ${CMAKE_DL_LIBS}
    LABELS cpg)
  target_compile_definitions(test_cpg PRIVATE CPG_PLUGIN_PATH="$<TARGET_FILE:cpg>")
  add_dependencies(test_cpg cpg)

  add_test(NAME cpg_plugin_exports
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DPLUGIN=$<TARGET_FILE:cpg>
            -P ${PROJECT_SOURCE_DIR}/cmake/check_plugin_exports.cmake)
  set_tests_properties(cpg_plugin_exports PROPERTIES LABELS cpg TIMEOUT 60)
endif()

# test_cpg_body: the cpg trials with the body (links Simbody; the plugin is dlopen()ed with
# RTLD_LOCAL as salamander-sim does), incl. a trial on Simbody's CPodes. Slow: ~2 min.
if(TARGET cpg AND TARGET salamander::salamander)
  salamander_test(test_cpg_body SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_cpg_body.cpp
    LIBS salamander::salamander LABELS "cpg;slow" TIMEOUT 900)
  add_dependencies(test_cpg_body cpg)
endif()
