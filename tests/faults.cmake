salamander_test(test_faults SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_faults.cpp LIBS salamander::salamander
  LABELS "faults")
