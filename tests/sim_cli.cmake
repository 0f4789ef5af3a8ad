# salamander-sim command-line tests: flags, exit codes, config validation (trial files set only
# trial settings and controller parameters, DESIGN 10b), --print-config, --summary-json,
# determinism, snapshot/resume. The gtest runs the built binary. Included by tests/CMakeLists.txt.
if(TARGET salamander-sim)
  salamander_test(test_sim_cli
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_sim_cli.cpp
    LIBS salamander::salamander
    LABELS cli
    TIMEOUT 300)
  target_compile_definitions(test_sim_cli PRIVATE
    SALAMANDER_SIM_EXE="$<TARGET_FILE:salamander-sim>"
    SALAMANDER_ANALYZE_EXE="$<TARGET_FILE:salamander-analyze>"
    SALAMANDER_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/sim_cli_out")
  # Every shipped trial's plugin must be built (ShippedTrialsLoadAndSetOnlyTrialKeys creates it).
  add_dependencies(test_sim_cli salamander-sim salamander-analyze salamander_plugins)
endif()
