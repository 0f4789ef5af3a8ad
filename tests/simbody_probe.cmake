# simbody_ndebug_probe: the configure-time probe (cmake/probe/simbody_ndebug_probe.cpp), built
# with the NDEBUG flag the whole project uses for Simbody (SALAMANDER_SIMBODY_NDEBUG, cmake/
# SalamanderDeps.cmake), steps a pendulum and must get it right: the flag matches the library.
add_executable(simbody_ndebug_probe ${PROJECT_SOURCE_DIR}/cmake/probe/simbody_ndebug_probe.cpp)
target_link_libraries(simbody_ndebug_probe PRIVATE salamander_simbody)
add_test(NAME simbody_ndebug_probe COMMAND simbody_ndebug_probe)
set_tests_properties(simbody_ndebug_probe PROPERTIES LABELS "physics" TIMEOUT 60)
