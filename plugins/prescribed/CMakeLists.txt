# prescribed: the open-loop pattern generators of Harischandra et al. 2010 (Eqs. 2-3).
# The logic is a plain static library (tests link it directly; no Simbody); prescribed.so is a
# thin shim exporting only salamander_plugin_entry.
add_library(salamander_prescribed_core STATIC src/params.cpp src/controller.cpp)
target_include_directories(salamander_prescribed_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(salamander_prescribed_core PUBLIC salamander_plugin_sdk)
set_target_properties(salamander_prescribed_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
salamander_strict(salamander_prescribed_core)

salamander_add_plugin(prescribed SOURCES src/plugin.cpp NAME prescribed)
target_link_libraries(prescribed PRIVATE salamander_prescribed_core)
salamander_strict(prescribed)
