# salamander-plot (docs/figures.md): a Python 3 script, not compiled. configure_file writes two
# copies of tools/salamander-plot:
#   build tree  ${CMAKE_BINARY_DIR}/tools/salamander-plot, importing the `salamander` package
#               from ${SALAMANDER_PYTHON_DIR} (built by the target salamander_lcmtypes_python);
#   installed   <prefix>/bin/salamander-plot, importing it from SALAMANDER_PYTHON_INSTALL_DIR
#               (relative to the script's own folder, so the prefix can move).
# Either copy falls back to PYTHONPATH when its folder holds no salamander/log.py.
if(EXISTS /usr/bin/python3)
  set(_sal_plot_python_default /usr/bin/python3)   # Debian's, with python3-numpy/-matplotlib
else()
  set(_sal_plot_python_default "/usr/bin/env python3")
endif()
set(SALAMANDER_PLOT_PYTHON ${_sal_plot_python_default} CACHE STRING
    "Interpreter line (#!) of salamander-plot: a Python 3 with numpy and matplotlib")

set(_sal_plot_src ${CMAKE_CURRENT_SOURCE_DIR}/salamander-plot)
set(SALAMANDER_PLOT_EXECUTABLE ${CMAKE_CURRENT_BINARY_DIR}/salamander-plot CACHE INTERNAL
    "Build-tree salamander-plot script")

# Build tree: the absolute build-tree package folder.
set(SALAMANDER_PLOT_PACKAGE_DIR ${SALAMANDER_PYTHON_DIR})
configure_file(${_sal_plot_src} ${SALAMANDER_PLOT_EXECUTABLE} @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                   WORLD_READ WORLD_EXECUTE)

# Installed: the package folder relative to bin/ (absolute if SALAMANDER_PYTHON_INSTALL_DIR is).
if(IS_ABSOLUTE "${SALAMANDER_PYTHON_INSTALL_DIR}")
  set(SALAMANDER_PLOT_PACKAGE_DIR ${SALAMANDER_PYTHON_INSTALL_DIR})
elseif(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  set(SALAMANDER_PLOT_PACKAGE_DIR ${CMAKE_INSTALL_PREFIX}/${SALAMANDER_PYTHON_INSTALL_DIR})
else()
  file(RELATIVE_PATH SALAMANDER_PLOT_PACKAGE_DIR
       /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${SALAMANDER_PYTHON_INSTALL_DIR})
endif()
configure_file(${_sal_plot_src} ${CMAKE_CURRENT_BINARY_DIR}/install/salamander-plot @ONLY)
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/install/salamander-plot
  DESTINATION ${CMAKE_INSTALL_BINDIR})
unset(SALAMANDER_PLOT_PACKAGE_DIR)
