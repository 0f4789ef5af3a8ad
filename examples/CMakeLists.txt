file(GLOB _ex_cmake CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(_f ${_ex_cmake})
  include(${_f})
endforeach()
