# A project outside libsalamander's tree that uses its installed SDK.
cmake_minimum_required(VERSION 3.22)
project(salamander_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(salamander 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE salamander::salamander)
target_compile_definitions(consumer PRIVATE CONSUMER_CONFIG_DIR="${SALAMANDER_CONFIG_DIR}")

# An out-of-tree controller plugin built with the installed helper.
salamander_add_plugin(consumer_plugin SOURCES plugin.cpp NAME consumer_plugin
  OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
