# examples/plugin: a controller plugin built with salamander_add_plugin, loaded by
# salamander-sim --controller <path> (included by examples/CMakeLists.txt). It is not installed
# and lands in its own directory, so it never shows up among the known plugins.
# As a project using the installed SDK would (find_package(salamander) includes this file).
include(${PROJECT_SOURCE_DIR}/cmake/SalamanderPlugin.cmake)
set(SALAMANDER_EXAMPLE_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugin)
salamander_add_plugin(salamander_example_plugin
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/plugin/alternating_gait.cpp
  NAME alternating_gait NO_INSTALL OUTPUT_DIRECTORY ${SALAMANDER_EXAMPLE_PLUGIN_DIR})
salamander_strict(salamander_example_plugin)

if(SALAMANDER_BUILD_TESTS AND TARGET salamander-sim)
  enable_testing()  # the top-level CMakeLists enables testing only after this directory
  set(_ex_out ${CMAKE_CURRENT_BINARY_DIR}/plugin_out)
  # Run it: 0.5 s on the ground with a parameter set on the command line; exit 0, status ok in
  # the summary and the JSON, the plugin loaded from its own path.
  add_test(NAME example_plugin_run
    COMMAND ${CMAKE_COMMAND}
      "-DCMD=$<TARGET_FILE:salamander-sim>|--config|standing|--duration|0.5|--controller|$<TARGET_FILE:salamander_example_plugin>|--set|controller.alternating_gait.frequency_Hz=2|--summary-json|${_ex_out}/summary.json"
      -DEXPECT_RC=0
      "-DEXPECT=controller: alternating_gait ($<TARGET_FILE:salamander_example_plugin>)|status: ok"
      -DFILE=${_ex_out}/summary.json
      "-DFILE_EXPECT=\"status\": \"ok\"|\"sim_time_s\": 0.5|\"upright\": true"
      -DWORKDIR=${_ex_out}
      -P ${PROJECT_SOURCE_DIR}/tests/cli/run_and_check.cmake)
  # Its declared parameters, with the value given and the defaults, in --print-config.
  add_test(NAME example_plugin_print_config
    COMMAND ${CMAKE_COMMAND}
      "-DCMD=$<TARGET_FILE:salamander-sim>|--config|standing|--controller|$<TARGET_FILE:salamander_example_plugin>|--set|controller.alternating_gait.swing=0.4|--print-config"
      -DEXPECT_RC=0
      "-DEXPECT=# controller 'alternating_gait' from $<TARGET_FILE:salamander_example_plugin>|#   frequency_Hz: 1.0|#   swing: 0.4|#   posture: 0.2"
      -DWORKDIR=${_ex_out}
      -P ${PROJECT_SOURCE_DIR}/tests/cli/run_and_check.cmake)
  # A parameter outside its declared range is rejected (exit 1) naming it.
  add_test(NAME example_plugin_bad_parameter
    COMMAND ${CMAKE_COMMAND}
      "-DCMD=$<TARGET_FILE:salamander-sim>|--config|standing|--controller|$<TARGET_FILE:salamander_example_plugin>|--set|controller.alternating_gait.frequency_Hz=50"
      -DEXPECT_RC=1
      "-DEXPECT=parameter 'frequency_Hz' of controller plugin '$<TARGET_FILE:salamander_example_plugin>'|out of range"
      -DWORKDIR=${_ex_out}
      -P ${PROJECT_SOURCE_DIR}/tests/cli/run_and_check.cmake)
  set_tests_properties(example_plugin_run example_plugin_print_config example_plugin_bad_parameter
    PROPERTIES LABELS examples TIMEOUT 300
    ENVIRONMENT_MODIFICATION "SALAMANDER_PLUGIN_PATH=unset:;SALAMANDER_CONFIG_PATH=unset:")
endif()
