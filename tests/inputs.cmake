# Issue 13, "Inputs", "Files" and the config lookup: out-of-range values, unreadable config
# files and clashing output files are errors (exit 1) that name the file, key or option, the
# value found and the value expected. test_config_inputs is the config layer alone (no
# Simbody); test_sim_files runs the built salamander-sim as a process.
salamander_test(test_config_inputs SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_config_inputs.cpp
  LIBS salamander_core LABELS config)
if(TARGET salamander-sim)
  salamander_test(test_sim_files
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_sim_files.cpp
    LIBS salamander::salamander
    LABELS cli
    TIMEOUT 300)
  target_compile_definitions(test_sim_files PRIVATE
    SALAMANDER_SIM_EXE="$<TARGET_FILE:salamander-sim>"
    SALAMANDER_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/sim_files_out")
  add_dependencies(test_sim_files salamander-sim salamander_plugins)
endif()
