salamander_test(test_trial_api SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_trial_api.cpp LIBS salamander::salamander
  LABELS "trial_api")
