# libsalamander.
#  src/core/*.cpp : code that never includes Simbody (config, metrics, plugins, telemetry).
#                   Also an OBJECT library of its own, so tests and fuzzers can use it alone.
#  src/body/      : the body plan (named indices) and the Simbody tree          } Simbody code,
#  src/forces/    : the force terms (muscles and stops, ground contact, water)   } compiled with
#  src/step/      : the integrators (Simbody's, the reference mode)              } -UNDEBUG
#  src/sim/       : the simulation (tick loop, health, samples, snapshots), trials
file(GLOB SALAMANDER_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
file(GLOB SALAMANDER_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/body/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/forces/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/step/*.cpp)

add_library(salamander_core OBJECT ${SALAMANDER_CORE_SOURCES})
target_include_directories(salamander_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(salamander_core PUBLIC yaml-cpp Eigen3::Eigen LCM::lcm salamander_lcmtypes
  ${CMAKE_DL_LIBS} Threads::Threads)
set(SALAMANDER_PATH_DEFINITIONS
  SALAMANDER_VERSION="${PROJECT_VERSION}"
  SALAMANDER_BUILD_LIB_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  SALAMANDER_BUILD_PLUGIN_DIR="${SALAMANDER_BUILD_PLUGIN_DIR}"
  SALAMANDER_INSTALL_PLUGIN_SUBDIR="${SALAMANDER_PLUGIN_INSTALL_DIR}"
  SALAMANDER_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  SALAMANDER_INSTALL_CONFIG_SUBDIR="${SALAMANDER_CONFIG_INSTALL_DIR}")
target_compile_definitions(salamander_core PRIVATE ${SALAMANDER_PATH_DEFINITIONS})
salamander_strict(salamander_core)

add_library(salamander SHARED ${SALAMANDER_SIM_SOURCES} $<TARGET_OBJECTS:salamander_core>)
add_library(salamander::salamander ALIAS salamander)
target_include_directories(salamander PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${SALAMANDER_LCMTYPES_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(salamander PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(salamander PRIVATE salamander_simbody yaml-cpp Eigen3::Eigen LCM::lcm
  ${CMAKE_DL_LIBS} Threads::Threads)
add_dependencies(salamander salamander_lcmtypes)
target_compile_definitions(salamander PRIVATE ${SALAMANDER_PATH_DEFINITIONS})
set_target_properties(salamander PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME salamander)
salamander_strict(salamander)

install(TARGETS salamander EXPORT salamanderTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/salamander DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Headers a plugin needs (header-only; no link to libsalamander).
add_library(salamander_plugin_sdk INTERFACE)
add_library(salamander::plugin_sdk ALIAS salamander_plugin_sdk)
target_include_directories(salamander_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(salamander_plugin_sdk INTERFACE cxx_std_17)
set_target_properties(salamander_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
install(TARGETS salamander_plugin_sdk EXPORT salamanderTargets)
