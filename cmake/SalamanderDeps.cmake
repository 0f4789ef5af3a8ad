# Finds every dependency from Debian's packages.
find_package(Simbody REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(SUNDIALS REQUIRED CONFIG)
find_package(LCM REQUIRED)   # cmake/FindLCM.cmake: LCM 1.3.1 ships no CMake config

# Simbody as a SYSTEM include. A class layout in Simbody's headers depends on NDEBUG, so every
# unit that includes Simbody must be compiled as the library was: Debian's build has no NDEBUG
# (-UNDEBUG, DESIGN 12); a Release build of Simbody (e.g. -DSimbody_DIR=<its prefix>/lib/cmake/simbody)
# has it (-DNDEBUG). SALAMANDER_SIMBODY_NDEBUG=AUTO finds out by running a probe built both ways
# (cmake/probe/simbody_ndebug_probe.cpp): only the matching one runs.
set(SALAMANDER_SIMBODY_NDEBUG AUTO CACHE STRING
    "Compile Simbody users with NDEBUG (ON: a Release Simbody; OFF: Debian's; AUTO: probe)")
set_property(CACHE SALAMANDER_SIMBODY_NDEBUG PROPERTY STRINGS AUTO ON OFF)
if(SALAMANDER_SIMBODY_NDEBUG STREQUAL "AUTO")
  if(NOT DEFINED SALAMANDER_SIMBODY_NDEBUG_PROBED OR
     NOT "${SALAMANDER_SIMBODY_NDEBUG_PROBED_FOR}" STREQUAL "${Simbody_DIR}")
    set(_probe_result "")
    foreach(_flag -UNDEBUG -DNDEBUG)
      string(MAKE_C_IDENTIFIER "${_flag}" _id)
      try_run(_run_rc _compile_ok
              "${CMAKE_BINARY_DIR}/simbody_ndebug_probe${_id}"
              "${CMAKE_CURRENT_LIST_DIR}/probe/simbody_ndebug_probe.cpp"
              CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${Simbody_INCLUDE_DIR}"
              COMPILE_DEFINITIONS ${_flag}
              LINK_LIBRARIES ${Simbody_LIBRARIES}
              COMPILE_OUTPUT_VARIABLE _compile_out
              RUN_OUTPUT_VARIABLE _run_out)
      if(NOT _compile_ok)
        message(FATAL_ERROR "salamander: the Simbody probe (cmake/probe/simbody_ndebug_probe.cpp) does not "
                "compile against Simbody ${Simbody_VERSION} in ${Simbody_DIR} with ${_flag}:\n${_compile_out}")
      endif()
      if("${_run_rc}" STREQUAL "0")
        set(_probe_result "${_flag}")
        break()
      endif()
    endforeach()
    if(_probe_result STREQUAL "")
      message(FATAL_ERROR "salamander: a one-body Simbody system crashes both with -UNDEBUG and with "
              "-DNDEBUG against Simbody ${Simbody_VERSION} in ${Simbody_DIR}; set "
              "SALAMANDER_SIMBODY_NDEBUG=ON or OFF to say how that Simbody was built")
    endif()
    if(_probe_result STREQUAL "-DNDEBUG")
      set(SALAMANDER_SIMBODY_NDEBUG_PROBED ON CACHE INTERNAL "")
    else()
      set(SALAMANDER_SIMBODY_NDEBUG_PROBED OFF CACHE INTERNAL "")
    endif()
    set(SALAMANDER_SIMBODY_NDEBUG_PROBED_FOR "${Simbody_DIR}" CACHE INTERNAL "")
  endif()
  set(_simbody_ndebug ${SALAMANDER_SIMBODY_NDEBUG_PROBED})
elseif(SALAMANDER_SIMBODY_NDEBUG)
  set(_simbody_ndebug ON)
else()
  set(_simbody_ndebug OFF)
endif()
if(_simbody_ndebug)
  set(SALAMANDER_SIMBODY_NDEBUG_FLAG -DNDEBUG)
else()
  set(SALAMANDER_SIMBODY_NDEBUG_FLAG -UNDEBUG)
endif()
message(STATUS "salamander: Simbody ${Simbody_VERSION} from ${Simbody_DIR}; its users compiled with "
        "${SALAMANDER_SIMBODY_NDEBUG_FLAG} (SALAMANDER_SIMBODY_NDEBUG=${SALAMANDER_SIMBODY_NDEBUG})")
add_library(salamander_simbody INTERFACE)
target_include_directories(salamander_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(salamander_simbody INTERFACE ${Simbody_LIBRARIES})
target_compile_options(salamander_simbody INTERFACE ${SALAMANDER_SIMBODY_NDEBUG_FLAG})
