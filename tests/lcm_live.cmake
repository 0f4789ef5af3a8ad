# Live LCM tests (label "lcm"; docs/telemetry.md): the real LCM tools against salamander-sim.
# Included by tests/CMakeLists.txt. Tests that use udpm:// run in a network namespace they create
# (tests/lcm_live/netns.sh: unshare -n, lo up, 224.0.0.0/4 via lo, ttl=0); none uses the host's.
#
#   lcm_spy_script          tools/salamander-spy: --help, jar lookup (build tree, installed, env)
#   lcm_live_logger         lcm-logger on udpm:// vs --log: same counts, samples and analysis
#   lcm_live_spy            salamander-spy under Xvfb + SpyCheck (lcm-spy's type database)
#   sim_signals             SIGINT/SIGTERM: exit 130/143, interrupted status, log readable
#   LoggingInvariance*      test_logging_invariance: logging never changes the trial
#
# `ninja salamander_lcm_live` builds everything they need (ALL builds it too).
# The udpm and Xvfb tests exit 77 (SKIP) when no namespace can be made or a tool is missing.

set(_live_dir ${CMAKE_CURRENT_LIST_DIR}/lcm_live)
set(_live_out ${CMAKE_CURRENT_BINARY_DIR}/lcm_live_out)

if(NOT (TARGET salamander-sim AND TARGET salamander-analyze))
  message(STATUS "salamander: lcm live tests need salamander-sim and salamander-analyze; skipped")
  return()
endif()

add_custom_target(salamander_lcm_live ALL)
add_dependencies(salamander_lcm_live salamander-sim salamander-analyze salamander_plugins)

# salamander-log-info LOG: prints ReadLog(LOG).channel_counts, samples, end, last sample.
add_executable(salamander-log-info ${_live_dir}/log_info.cpp)
target_link_libraries(salamander-log-info PRIVATE salamander::salamander)
salamander_strict(salamander-log-info)
add_dependencies(salamander_lcm_live salamander-log-info)

# Logging never changes the trial (in-process, and through salamander-sim).
salamander_test(test_logging_invariance
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_logging_invariance.cpp
  LIBS salamander::salamander
  LABELS lcm
  TIMEOUT 600)
target_compile_definitions(test_logging_invariance PRIVATE
  SALAMANDER_SIM_EXE="$<TARGET_FILE:salamander-sim>"
  SALAMANDER_TEST_WORK_DIR="${_live_out}/logging_invariance")
add_dependencies(test_logging_invariance salamander-sim salamander_plugins)
add_dependencies(salamander_lcm_live test_logging_invariance)

# Signals (no network).
find_program(SALAMANDER_PYTHON3 NAMES python3 HINTS /usr/bin)
if(SALAMANDER_PYTHON3)
  add_test(NAME sim_signals
    COMMAND ${SALAMANDER_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/signals/test_signals.py
            $<TARGET_FILE:salamander-sim> $<TARGET_FILE:salamander-log-info> ${_live_out}/signals)
  set_tests_properties(sim_signals PROPERTIES LABELS "lcm;signals" TIMEOUT 300)
endif()

# lcm-logger on a live stream.
add_test(NAME lcm_live_logger
  COMMAND bash ${_live_dir}/run_logger_test.sh $<TARGET_FILE:salamander-sim>
          $<TARGET_FILE:salamander-analyze> $<TARGET_FILE:salamander-log-info> ${_live_out}/logger)
set_tests_properties(lcm_live_logger PROPERTIES LABELS "lcm;udpm" TIMEOUT 300 SKIP_RETURN_CODE 77
  RESOURCE_LOCK salamander_lcm_live)  # CPU-heavy (paced trials); their namespaces are separate

# lcm-spy: the script, and the viewer on a live stream.
if(SALAMANDER_LCMTYPES_JAR AND TARGET salamander_lcmtypes_java)
  add_dependencies(salamander_lcm_live salamander_lcmtypes_java)
  add_test(NAME lcm_spy_script
    COMMAND bash ${_live_dir}/run_spy_script_test.sh ${SALAMANDER_SPY_SCRIPT} ${SALAMANDER_SPY_INSTALL_SCRIPT}
            ${SALAMANDER_LCMTYPES_JAR} ${_live_out}/spy_script)
  set_tests_properties(lcm_spy_script PROPERTIES LABELS "lcm;spy" TIMEOUT 120)

  # SpyCheck.class, compiled against lcm.jar and the types jar.
  set(_spycheck_dir ${_live_out}/spycheck-classes)
  add_custom_command(OUTPUT ${_spycheck_dir}/SpyCheck.class
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_spycheck_dir}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -Xlint:-options
            -classpath ${LCM_JAR}:${SALAMANDER_LCMTYPES_JAR} -d ${_spycheck_dir} ${_live_dir}/SpyCheck.java
    DEPENDS ${_live_dir}/SpyCheck.java ${SALAMANDER_LCMTYPES_JAR}
    COMMENT "javac: SpyCheck (lcm live tests)"
    VERBATIM)
  add_custom_target(salamander_spycheck DEPENDS ${_spycheck_dir}/SpyCheck.class)
  add_dependencies(salamander_spycheck salamander_lcmtypes_java)
  add_dependencies(salamander_lcm_live salamander_spycheck)

  add_test(NAME lcm_live_spy
    COMMAND bash ${_live_dir}/run_spy_test.sh ${SALAMANDER_SPY_SCRIPT} $<TARGET_FILE:salamander-sim>
            ${_spycheck_dir} ${SALAMANDER_LCMTYPES_JAR} ${_live_out}/spy)
  set_tests_properties(lcm_live_spy PROPERTIES LABELS "lcm;udpm;spy" TIMEOUT 300 SKIP_RETURN_CODE 77
    RESOURCE_LOCK salamander_lcm_live)
else()
  message(STATUS "salamander: no salamander_lcmtypes.jar; lcm_spy_script and lcm_live_spy not added")
endif()
