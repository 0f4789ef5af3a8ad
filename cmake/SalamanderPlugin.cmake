# salamander_add_plugin(<target> SOURCES <src>... [NAME <plugin-name>] [NO_INSTALL])
#
# Builds a controller plugin: a MODULE library named <plugin-name>.so (default: the target name)
# that exports only salamander_plugin_entry. Works in-tree and from an installed SDK
# (find_package(salamander) includes this file).
set_property(GLOBAL PROPERTY SALAMANDER_PLUGIN_MAP ${CMAKE_CURRENT_LIST_DIR}/salamander_plugin.map)

function(salamander_add_plugin target)
  cmake_parse_arguments(P "NO_INSTALL" "NAME;OUTPUT_DIRECTORY" "SOURCES" ${ARGN})
  if(NOT P_NAME)
    set(P_NAME ${target})
  endif()
  add_library(${target} MODULE ${P_SOURCES})
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${P_NAME}
    CXX_VISIBILITY_PRESET hidden C_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(TARGET salamander_plugin_sdk)
    target_link_libraries(${target} PRIVATE salamander_plugin_sdk)
  elseif(TARGET salamander::plugin_sdk)
    target_link_libraries(${target} PRIVATE salamander::plugin_sdk)
  endif()
  get_property(_SALAMANDER_PLUGIN_MAP GLOBAL PROPERTY SALAMANDER_PLUGIN_MAP)
  # Only the entry point is exported (hidden visibility does not cover std:: templates), and
  # static libraries linked in stay private (e.g. SUNDIALS in the cpg plugin, DESIGN 12).
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic -Wl,--no-undefined
    -Wl,--version-script=${_SALAMANDER_PLUGIN_MAP})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${_SALAMANDER_PLUGIN_MAP})
  if(P_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIRECTORY})
  elseif(DEFINED SALAMANDER_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SALAMANDER_BUILD_PLUGIN_DIR})
  endif()
  if(TARGET salamander_plugins AND CMAKE_CURRENT_SOURCE_DIR MATCHES "^${PROJECT_SOURCE_DIR}/plugins/")
    add_dependencies(salamander_plugins ${target})
  endif()
  if(NOT P_NO_INSTALL AND DEFINED SALAMANDER_PLUGIN_INSTALL_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION ${SALAMANDER_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
