# cpg: amplitude-controlled phase-oscillator CPG (Ijspeert et al. 2007) integrated with CVODE.
#
# Simbody's libSimTKmath exports SUNDIALS-2.x-era N_V*/CVode* symbols with the same names as
# SUNDIALS 6 but another layout. So the network and all SUNDIALS code live in a static, PIC
# library that never includes Simbody, linked against SUNDIALS' *static* archives; the plugin
# MODULE links it with hidden visibility and --exclude-libs,ALL -Bsymbolic (from
# salamander_add_plugin), so cpg.so exports only salamander_plugin_entry and binds its own
# SUNDIALS copy whatever the host has loaded. The test cpg_plugin_exports checks that.

add_library(salamander_cpg_core STATIC
  src/network.cpp
  src/params.cpp
  src/controller.cpp)
target_include_directories(salamander_cpg_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# cvode_static already bundles nvector_serial, the dense matrix/linear solver and both
# nonlinear solvers in Debian's 6.4.1 build; the others are listed for builds that split them.
target_link_libraries(salamander_cpg_core
  PUBLIC salamander_plugin_sdk Eigen3::Eigen
  PRIVATE SUNDIALS::cvode_static SUNDIALS::nvecserial_static SUNDIALS::sunmatrixdense_static
          SUNDIALS::sunlinsoldense_static SUNDIALS::sunnonlinsolnewton_static
          SUNDIALS::sunnonlinsolfixedpoint_static)
set_target_properties(salamander_cpg_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
salamander_strict(salamander_cpg_core)

salamander_add_plugin(cpg SOURCES src/plugin.cpp NAME cpg)
target_link_libraries(cpg PRIVATE salamander_cpg_core)
# Hidden visibility does not reach std:: template instantiations (libstdc++ gives namespace std
# default visibility); the version script makes everything but the entry point local.
salamander_strict(cpg)
