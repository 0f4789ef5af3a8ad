# salamander-spy (tools/salamander-spy): lcm-spy with the salamander LCM types on its classpath.
# Two copies are configured from the one template (configure_file, @ONLY):
#   build/tools/salamander-spy        knows the build tree's ${SALAMANDER_LCMTYPES_JAR}
#   build/tools/install/salamander-spy  installed to bin/; finds <prefix>/share/java/salamander_lcmtypes.jar
# Both also honour $SALAMANDER_LCMTYPES_JAR. See docs/telemetry.md ("Live viewing").
find_file(SALAMANDER_JCHART2D_JAR jchart2d.jar PATHS /usr/share/java NO_DEFAULT_PATH
          DOC "jchart2d.jar (Debian libjchart2d-java), needed by lcm-spy")
set(_spy_lcm_jar "${LCM_JAR}")
if(NOT _spy_lcm_jar)
  set(_spy_lcm_jar /usr/share/java/lcm.jar)
endif()
set(_spy_jchart "${SALAMANDER_JCHART2D_JAR}")
if(NOT _spy_jchart)
  set(_spy_jchart /usr/share/java/jchart2d.jar)
  message(STATUS "salamander: jchart2d.jar not found (libjchart2d-java); salamander-spy will ask for it")
endif()

set(SALAMANDER_SPY_LCM_JAR "${_spy_lcm_jar}")
set(SALAMANDER_SPY_JCHART2D_JAR "${_spy_jchart}")
set(SALAMANDER_SPY_TYPES_JAR_IN_PREFIX "${CMAKE_INSTALL_DATADIR}/java/salamander_lcmtypes.jar")
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  file(RELATIVE_PATH SALAMANDER_SPY_PREFIX_FROM_BINDIR "${CMAKE_INSTALL_BINDIR}" "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH SALAMANDER_SPY_PREFIX_FROM_BINDIR "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix")
endif()
if(SALAMANDER_SPY_PREFIX_FROM_BINDIR STREQUAL "")
  set(SALAMANDER_SPY_PREFIX_FROM_BINDIR ".")
endif()

# Build-tree copy.
set(SALAMANDER_SPY_BUILD_TYPES_JAR "${SALAMANDER_LCMTYPES_JAR}")
set(SALAMANDER_SPY_SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/salamander-spy CACHE INTERNAL
    "Build-tree salamander-spy (lcm-spy with the salamander types)")
configure_file(${CMAKE_CURRENT_LIST_DIR}/salamander-spy ${SALAMANDER_SPY_SCRIPT} @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
# Installed copy: no build-tree path in it.
set(SALAMANDER_SPY_BUILD_TYPES_JAR "")
set(SALAMANDER_SPY_INSTALL_SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/install/salamander-spy CACHE INTERNAL
    "salamander-spy as installed to bin/")
configure_file(${CMAKE_CURRENT_LIST_DIR}/salamander-spy ${SALAMANDER_SPY_INSTALL_SCRIPT} @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(PROGRAMS ${SALAMANDER_SPY_INSTALL_SCRIPT} DESTINATION ${CMAKE_INSTALL_BINDIR})

# `ninja salamander_spy` builds what the script needs (the types jar).
add_custom_target(salamander_spy)
if(TARGET salamander_lcmtypes_java)
  add_dependencies(salamander_spy salamander_lcmtypes_java)
endif()
