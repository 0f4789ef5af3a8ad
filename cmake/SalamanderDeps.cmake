# Finds every dependency from Debian's packages.
find_package(Simbody REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(SUNDIALS REQUIRED CONFIG)
find_package(LCM REQUIRED)   # cmake/FindLCM.cmake: LCM 1.3.1 ships no CMake config

# Simbody as a SYSTEM include; Debian's build has no NDEBUG and a class layout depends on it,
# so every unit that includes Simbody is compiled with -UNDEBUG (DESIGN 12).
add_library(salamander_simbody INTERFACE)
target_include_directories(salamander_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(salamander_simbody INTERFACE ${Simbody_LIBRARIES})
target_compile_options(salamander_simbody INTERFACE -UNDEBUG)
