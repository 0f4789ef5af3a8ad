# A project outside libsalamander's tree that uses its installed SDK.
cmake_minimum_required(VERSION 3.22)
project(salamander_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(salamander 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE salamander::salamander)
target_compile_definitions(consumer PRIVATE CONSUMER_CONFIG_DIR="${SALAMANDER_CONFIG_DIR}")

# The README's "Linking the library" example, wrapped in a main() (run_consumer_test.sh
# extracts it): it must build against the install and exit 0.
add_executable(readme_example readme_example.cpp)
target_include_directories(readme_example PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
configure_file(${README_EXAMPLE_BODY} ${CMAKE_CURRENT_BINARY_DIR}/readme_example_body.inc COPYONLY)
target_link_libraries(readme_example PRIVATE salamander::salamander)

# The README's plugin example, as written (run_consumer_test.sh extracts it), with the helper
# and the commands the README shows.
if(README_PLUGIN)
  configure_file(${README_PLUGIN} ${CMAKE_CURRENT_BINARY_DIR}/constant.cpp COPYONLY)
  salamander_add_plugin(constant SOURCES ${CMAKE_CURRENT_BINARY_DIR}/constant.cpp
    OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# An out-of-tree controller plugin built with the installed helper.
salamander_add_plugin(consumer_plugin SOURCES plugin.cpp NAME consumer_plugin
  OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
