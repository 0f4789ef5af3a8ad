# examples/linked_controller: a program linking salamander::salamander with its own
# salamander::Controller subclass, running a 1 s trial with RunTrial (included by
# examples/CMakeLists.txt).
add_executable(salamander_example_linked_controller
  ${CMAKE_CURRENT_LIST_DIR}/linked_controller/main.cpp)
target_link_libraries(salamander_example_linked_controller PRIVATE salamander::salamander)
salamander_strict(salamander_example_linked_controller)

if(SALAMANDER_BUILD_TESTS)
  # The top-level CMakeLists enables testing only after this directory: enable it here.
  enable_testing()
  # 1 s of simulated walking: the trial runs to its end (exit 0), the controller was stepped
  # once per 1 ms control tick, the animal stays upright, the summary JSON is printed.
  add_test(NAME example_linked_controller
    COMMAND ${CMAKE_COMMAND}
      "-DCMD=$<TARGET_FILE:salamander_example_linked_controller>|1.0"
      -DEXPECT_RC=0
      "-DEXPECT=controller 'alternating_limbs' stepped 1000 times; status ok|\"status\": \"ok\"|\"sim_time_s\": 1,|\"upright\": true|\"duty_factor\": {\"lf\": "
      -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/linked_controller_out
      -P ${PROJECT_SOURCE_DIR}/tests/cli/run_and_check.cmake)
  set_tests_properties(example_linked_controller PROPERTIES
    LABELS examples TIMEOUT 300
    ENVIRONMENT_MODIFICATION "SALAMANDER_PLUGIN_PATH=unset:;SALAMANDER_CONFIG_PATH=unset:")
endif()
