# Snapshot integrity (issue 13): a snapshot is refused for another trial config, model or
# controller, for any flipped byte or truncation, and for a count larger than its file; every
# count is bounded before anything is allocated. Library API, 0.02-0.06 s trials with the tonic
# plugin (tonic.so, also copied with bytes appended: a plugin's file is not its identity).
# Included by tests/CMakeLists.txt. Runs in the sanitizer suite (label "snapshot").
if(TARGET tonic)
  salamander_test(test_snapshot_integrity SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_snapshot_integrity.cpp
    LIBS salamander::salamander LABELS "snapshot" TIMEOUT 300)
  target_compile_definitions(test_snapshot_integrity PRIVATE
    TONIC_PLUGIN_PATH="$<TARGET_FILE:tonic>"
    SALAMANDER_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/snapshot_integrity_out")
  add_dependencies(test_snapshot_integrity tonic)
endif()
