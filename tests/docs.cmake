# Docs that cannot drift (issue 20 item 11): every fenced block of README.md and docs/*.md is run
# by a test or marked with the reason it is not (tests/docs/check_doc_blocks.py); the marked
# `run` blocks run here (~15 s). The python blocks are python_docs' (python_bindings.cmake), the
# README's C++ example and plugin the consumer test's.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME doc_blocks
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_doc_blocks.py
          --root ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR} --python README.md docs/python.md)
set_tests_properties(doc_blocks PROPERTIES LABELS "docs;processes" TIMEOUT 300)
# The check itself: an unmarked block fails it, named by file and line.
add_test(NAME doc_blocks_unmarked_fails
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_doc_blocks.py
          --root ${CMAKE_CURRENT_SOURCE_DIR}/docs/unmarked --build ${PROJECT_BINARY_DIR})
set_tests_properties(doc_blocks_unmarked_fails PROPERTIES LABELS "docs"
  PASS_REGULAR_EXPRESSION "FAIL README.md:3: a ```sh block without a mark.*FAIL README.md:9: a ```sh block without a mark.*2 failure")
