# One test per trial config: each runs the trial (through the plugin, as salamander-sim does) and
# asserts the paper's figures (issue: prescribed gaits; DESIGN 11). Slow: label "trial".
salamander_test(test_trials SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_trials.cpp LIBS salamander::salamander
  LABELS "trial;slow" TIMEOUT 900)
add_dependencies(test_trials salamander_plugins)
