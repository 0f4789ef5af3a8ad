# LCM message types of libsalamander (LCM package `salamander`), see docs/telemetry.md.
# One type per file, file name = type name. lcm-gen (LCM 1.3.1, cmake/FindLCM.cmake) generates:
#   C++     ${SALAMANDER_LCMTYPES_INCLUDE_DIR}/salamander/<type>.hpp   (target salamander_lcmtypes)
#   Java    ${SALAMANDER_LCMTYPES_JAR} = build/lcmtypes/salamander_lcmtypes.jar  (for lcm-spy)
#   Python  ${SALAMANDER_PYTHON_DIR}/salamander/  : the generated type modules merged with
#           python/salamander/*.py (salamander.log) into one importable package;
#           put ${SALAMANDER_PYTHON_DIR} on PYTHONPATH.
# Installed: headers to include/salamander/, the jar to share/java/, the .lcm files to
# share/salamander/lcmtypes/, the Python package to ${SALAMANDER_PYTHON_INSTALL_DIR}.

file(GLOB SALAMANDER_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
list(SORT SALAMANDER_LCM_FILES)
set(_sal_types "")
foreach(_f ${SALAMANDER_LCM_FILES})
  get_filename_component(_t ${_f} NAME_WE)
  list(APPEND _sal_types ${_t})
endforeach()

# --- C++ ------------------------------------------------------------------------------------
set(SALAMANDER_LCMTYPES_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include CACHE INTERNAL
    "Generated LCM C++ headers: <dir>/salamander/<type>.hpp")
file(MAKE_DIRECTORY ${SALAMANDER_LCMTYPES_INCLUDE_DIR})
set(_sal_hpp "")
foreach(_t ${_sal_types})
  list(APPEND _sal_hpp ${SALAMANDER_LCMTYPES_INCLUDE_DIR}/salamander/${_t}.hpp)
endforeach()
add_custom_command(OUTPUT ${_sal_hpp}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${SALAMANDER_LCMTYPES_INCLUDE_DIR}/salamander
  COMMAND ${LCM_GEN_EXECUTABLE} -x --cpp-std c++11 --cpp-hpath ${SALAMANDER_LCMTYPES_INCLUDE_DIR}
          ${SALAMANDER_LCM_FILES}
  DEPENDS ${SALAMANDER_LCM_FILES}
  COMMENT "lcm-gen: C++ headers for salamander LCM types"
  VERBATIM)
add_custom_target(salamander_lcmtypes_cpp DEPENDS ${_sal_hpp})

add_library(salamander_lcmtypes INTERFACE)
# SYSTEM: the generated code is not ours to keep warning-free.
target_include_directories(salamander_lcmtypes SYSTEM INTERFACE
  $<BUILD_INTERFACE:${SALAMANDER_LCMTYPES_INCLUDE_DIR}>)
target_link_libraries(salamander_lcmtypes INTERFACE LCM::lcm)
add_dependencies(salamander_lcmtypes salamander_lcmtypes_cpp)

install(DIRECTORY ${SALAMANDER_LCMTYPES_INCLUDE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${SALAMANDER_LCM_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/salamander/lcmtypes)

# --- Java (lcm-spy) -------------------------------------------------------------------------
find_package(Java 1.8 COMPONENTS Development)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(SALAMANDER_LCMTYPES_JAR ${CMAKE_CURRENT_BINARY_DIR}/salamander_lcmtypes.jar CACHE INTERNAL
      "Java classes of the salamander LCM types (put on CLASSPATH for lcm-spy)")
  set(_sal_jdir ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(_sal_java "")
  foreach(_t ${_sal_types})
    list(APPEND _sal_java ${_sal_jdir}/src/salamander/${_t}.java)
  endforeach()
  add_custom_command(OUTPUT ${SALAMANDER_LCMTYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_sal_jdir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_sal_jdir}/src ${_sal_jdir}/classes
    COMMAND ${LCM_GEN_EXECUTABLE} -j --jpath ${_sal_jdir}/src ${SALAMANDER_LCM_FILES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 --release 8 -Xlint:-options
            -classpath ${LCM_JAR} -d ${_sal_jdir}/classes ${_sal_java}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${SALAMANDER_LCMTYPES_JAR} -C ${_sal_jdir}/classes .
    DEPENDS ${SALAMANDER_LCM_FILES}
    COMMENT "lcm-gen + javac: salamander_lcmtypes.jar"
    VERBATIM)
  add_custom_target(salamander_lcmtypes_java ALL DEPENDS ${SALAMANDER_LCMTYPES_JAR})
  install(FILES ${SALAMANDER_LCMTYPES_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
else()
  set(SALAMANDER_LCMTYPES_JAR "" CACHE INTERNAL "")
  message(STATUS "salamander: no javac/jar or lcm.jar; salamander_lcmtypes.jar (lcm-spy) not built")
endif()

# --- Python: generated types + python/salamander/*.py in one package -------------------------
set(SALAMANDER_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/python CACHE INTERNAL
    "Build-tree PYTHONPATH entry holding the `salamander` Python package")
set(SALAMANDER_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/salamander/python CACHE STRING
    "Where the `salamander` Python package is installed (relative to the prefix); e.g. lib/python3/dist-packages for a Debian package")
set(_sal_pygen ${CMAKE_CURRENT_BINARY_DIR}/python-gen)
set(_sal_pypkg ${SALAMANDER_PYTHON_DIR}/salamander)
file(GLOB SALAMANDER_PY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/salamander/*.py)
list(SORT SALAMANDER_PY_SOURCES)
set(_sal_py_gen_files "")
set(_sal_py_outputs "")
foreach(_t ${_sal_types})
  list(APPEND _sal_py_gen_files ${_sal_pygen}/salamander/${_t}.py)
  list(APPEND _sal_py_outputs ${_sal_pypkg}/${_t}.py)
endforeach()
foreach(_f ${SALAMANDER_PY_SOURCES})
  get_filename_component(_n ${_f} NAME)
  list(APPEND _sal_py_outputs ${_sal_pypkg}/${_n})
endforeach()
# lcm-gen's own __init__.py is dropped: python/salamander/__init__.py imports every *_t module.
add_custom_command(OUTPUT ${_sal_py_outputs}
  # (Only the files made here are replaced: the folder also holds the bindings, python/.)
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_sal_pygen}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${_sal_py_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_sal_pygen} ${_sal_pypkg}
  COMMAND ${LCM_GEN_EXECUTABLE} -p --ppath ${_sal_pygen} ${SALAMANDER_LCM_FILES}
  COMMAND ${CMAKE_COMMAND} -E copy ${_sal_py_gen_files} ${_sal_pypkg}
  COMMAND ${CMAKE_COMMAND} -E copy ${SALAMANDER_PY_SOURCES} ${_sal_pypkg}
  DEPENDS ${SALAMANDER_LCM_FILES} ${SALAMANDER_PY_SOURCES}
  COMMENT "lcm-gen: Python package salamander (types + salamander.log)"
  VERBATIM)
add_custom_target(salamander_lcmtypes_python ALL DEPENDS ${_sal_py_outputs})
install(DIRECTORY ${_sal_pypkg} DESTINATION ${SALAMANDER_PYTHON_INSTALL_DIR}
  PATTERN __pycache__ EXCLUDE)
