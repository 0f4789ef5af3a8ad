add_executable(salamander-sim ${CMAKE_CURRENT_SOURCE_DIR}/sim/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sim/sim_app.cpp)
target_link_libraries(salamander-sim PRIVATE salamander::salamander)
salamander_strict(salamander-sim)
set_target_properties(salamander-sim PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS salamander-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
