# salamander._core: the pybind11 bindings of libsalamander's Trial (issue 14), built into the
# build tree's Python package folder (${SALAMANDER_PYTHON_DIR}/salamander, beside the LCM types
# and salamander.log) and installed with it. Not built in the sanitizer and fuzzer trees: an
# instrumented extension cannot be imported by an uninstrumented interpreter.
# The interpreter is the one scripts/setup.sh's venv runs (Debian's python3): the module's ABI
# must match it.
if(SALAMANDER_SANITIZE)
  message(STATUS "salamander: Python bindings not built under SALAMANDER_SANITIZE")
  return()
endif()

if(SALAMANDER_PLOT_PYTHON)
  execute_process(COMMAND ${SALAMANDER_PLOT_PYTHON} -c "import sys; print(sys.base_prefix + '/bin/python3')"
                  OUTPUT_VARIABLE _sal_base_python OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _sal_rc)
  if(_sal_rc EQUAL 0 AND EXISTS "${_sal_base_python}" AND NOT Python3_EXECUTABLE)
    set(Python3_EXECUTABLE ${_sal_base_python})
  endif()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)  # Debian: pybind11-dev (scripts/setup.sh)

pybind11_add_module(salamander_python MODULE ${CMAKE_CURRENT_SOURCE_DIR}/src/core.cpp)
target_link_libraries(salamander_python PRIVATE salamander::salamander)
target_compile_definitions(salamander_python PRIVATE EIGEN_NO_DEBUG)
set_target_properties(salamander_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SALAMANDER_PYTHON_DIR}/salamander)
# The package folder is made by salamander_lcmtypes_python; the module goes in after it.
add_dependencies(salamander_python salamander_lcmtypes_python)
salamander_strict(salamander_python)

# Installed beside the package's Python files; it finds libsalamander relative to itself.
get_filename_component(_sal_py_dest ${CMAKE_INSTALL_PREFIX}/${SALAMANDER_PYTHON_INSTALL_DIR}/salamander ABSOLUTE)
get_filename_component(_sal_lib_dest ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR} ABSOLUTE)
file(RELATIVE_PATH _sal_py_to_lib ${_sal_py_dest} ${_sal_lib_dest})
set_target_properties(salamander_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_sal_py_to_lib}")
install(TARGETS salamander_python LIBRARY DESTINATION ${SALAMANDER_PYTHON_INSTALL_DIR}/salamander)
