file(GLOB _tool_cmake CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(_f ${_tool_cmake})
  include(${_f})
endforeach()
