# Trial metrics (Simbody-free): synthetic trajectories with known answers.
salamander_test(test_metrics SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_metrics.cpp LIBS salamander_core)
