# tonic: constant activations per muscle kind. The logic is a plain static library (tests link
# it directly); tonic.so is a thin shim exporting only salamander_plugin_entry.
add_library(salamander_tonic_core STATIC src/tonic.cpp)
target_include_directories(salamander_tonic_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(salamander_tonic_core PUBLIC salamander_plugin_sdk)
set_target_properties(salamander_tonic_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
salamander_strict(salamander_tonic_core)

salamander_add_plugin(tonic SOURCES src/plugin.cpp NAME tonic)
target_link_libraries(tonic PRIVATE salamander_tonic_core)
salamander_strict(tonic)
