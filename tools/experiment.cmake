# salamander-experiment: the paper's experiments, one command each (Python 3 + numpy).
set(SALAMANDER_EXPERIMENT_BIN_DIR ${CMAKE_BINARY_DIR}/tools)
set(SALAMANDER_EXPERIMENT_PYTHON_DIR ${SALAMANDER_PYTHON_DIR})
set(SALAMANDER_EXPERIMENT_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/experiment/salamander-experiment.in
  ${CMAKE_BINARY_DIR}/tools/salamander-experiment @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
# Installed: paths relative to the script (bin/ -> ../share/salamander/...).
set(SALAMANDER_EXPERIMENT_BIN_DIR "")
set(SALAMANDER_EXPERIMENT_PYTHON_DIR "")
set(SALAMANDER_EXPERIMENT_CONFIG_DIR "")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/experiment/salamander-experiment.in
  ${CMAKE_CURRENT_BINARY_DIR}/install/salamander-experiment @ONLY)
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/install/salamander-experiment DESTINATION ${CMAKE_INSTALL_BINDIR})
