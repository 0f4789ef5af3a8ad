# Physics of the body (Simbody model) and the config layer: numbers with tolerances.
salamander_test(test_body SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_body.cpp LIBS salamander::salamander
  LABELS physics TIMEOUT 900)
salamander_test(test_model_config SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_model_config.cpp
  LIBS salamander::salamander)
salamander_test(test_config SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_config.cpp LIBS salamander_core)
# Bit-identical trajectories of the reference integrators across restructurings (issue 12).
salamander_test(test_golden SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_golden.cpp LIBS salamander::salamander
  LABELS "physics;golden" TIMEOUT 900)
# The implicit contact stepper on small systems with closed-form answers (issue 12). It uses
# the library's private header step/implicit_stepper.hpp and Simbody directly.
salamander_test(test_implicit_stepper SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_implicit_stepper.cpp
  LIBS salamander::salamander salamander_simbody LABELS physics)
target_include_directories(test_implicit_stepper PRIVATE ${PROJECT_SOURCE_DIR}/libsalamander/src)
# The implicit stepper as the simulation's integrator: keys, determinism, resume, faults.
if(TARGET salamander-sim)
  salamander_test(test_implicit_sim SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_implicit_sim.cpp
    LIBS salamander::salamander LABELS "physics;cli" TIMEOUT 600)
  target_compile_definitions(test_implicit_sim PRIVATE
    SALAMANDER_SIM_EXE="$<TARGET_FILE:salamander-sim>"
    SALAMANDER_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/implicit_sim_out")
  add_dependencies(test_implicit_sim salamander-sim salamander_plugins)
endif()
