cmake_minimum_required(VERSION 3.22)
project(salamander VERSION 0.2.0
        DESCRIPTION "Neuromechanical simulation of the salamander Pleurodeles waltl"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(SALAMANDER_BUILD_TESTS "Build the test suite" ON)
option(SALAMANDER_BUILD_EXAMPLES "Build the examples" ON)
option(SALAMANDER_FUZZ "Build only the config fuzzers (clang, libFuzzer)" OFF)

option(SALAMANDER_SANITIZE "Build everything with AddressSanitizer and UBSan (gcc)" OFF)
if(SALAMANDER_SANITIZE)
  # vptr is off: GCC 12's vptr check misfires inside LCM 1.3.1's subscription callback.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

if(SALAMANDER_FUZZ)
  find_package(yaml-cpp REQUIRED)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

# Install locations (DESIGN 10b).
set(SALAMANDER_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/salamander/plugins)
set(SALAMANDER_CONFIG_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/salamander/config)
set(SALAMANDER_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/salamander)
# Where plugins land in the build tree (one folder, found by the loader).
set(SALAMANDER_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins-out)
file(MAKE_DIRECTORY ${SALAMANDER_BUILD_PLUGIN_DIR})

include(SalamanderDeps)
include(SalamanderWarnings)
include(SalamanderPlugin)

add_subdirectory(lcmtypes)
add_subdirectory(libsalamander)
add_subdirectory(plugins)
add_subdirectory(tools)
add_subdirectory(python)

if(SALAMANDER_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(SALAMANDER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY config/ DESTINATION ${SALAMANDER_CONFIG_INSTALL_DIR})

# Package config: one for the install (install-config/, installed), and one in the build tree
# itself, so that a plugin or program can use a build before it is installed
# (-Dsalamander_DIR=<build>): the build tree's targets, the source tree's SalamanderPlugin.cmake,
# the build's plugin folder and the source config folder.
configure_package_config_file(cmake/salamanderConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/install-config/salamanderConfig.cmake
  INSTALL_DESTINATION ${SALAMANDER_CMAKE_INSTALL_DIR}
  PATH_VARS SALAMANDER_PLUGIN_INSTALL_DIR SALAMANDER_CONFIG_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/salamanderConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
export(EXPORT salamanderTargets NAMESPACE salamander:: FILE ${CMAKE_CURRENT_BINARY_DIR}/salamanderTargets.cmake)
set(SALAMANDER_BUILD_TREE_SOURCE_CMAKE_DIR ${PROJECT_SOURCE_DIR}/cmake)
set(SALAMANDER_BUILD_TREE_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)
configure_file(cmake/salamanderBuildTreeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/salamanderConfig.cmake @ONLY)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/install-config/salamanderConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/salamanderConfigVersion.cmake
  cmake/SalamanderPlugin.cmake
  cmake/salamander_plugin.map
  DESTINATION ${SALAMANDER_CMAKE_INSTALL_DIR})
install(EXPORT salamanderTargets NAMESPACE salamander::
  DESTINATION ${SALAMANDER_CMAKE_INSTALL_DIR})
