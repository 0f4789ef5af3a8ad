# Config fuzzers (libFuzzer, clang-14): `cmake --preset fuzz && cmake --build --preset fuzz`.
# They link only the Simbody-free config code (config, model and trial-file loaders).
set(SALAMANDER_SRC ${PROJECT_SOURCE_DIR}/libsalamander/src/core)
add_library(salamander_config_fuzzlib STATIC
  ${SALAMANDER_SRC}/config.cpp ${SALAMANDER_SRC}/model.cpp ${SALAMANDER_SRC}/trial_config.cpp)
target_include_directories(salamander_config_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/libsalamander/include
  PRIVATE ${PROJECT_SOURCE_DIR}/libsalamander/src)
target_link_libraries(salamander_config_fuzzlib PUBLIC yaml-cpp ${CMAKE_DL_LIBS})
target_compile_definitions(salamander_config_fuzzlib PRIVATE
  SALAMANDER_VERSION="${PROJECT_VERSION}" SALAMANDER_BUILD_LIB_DIR="" SALAMANDER_SOURCE_CONFIG_DIR=""
  SALAMANDER_INSTALL_CONFIG_SUBDIR="share/salamander/config")
target_compile_options(salamander_config_fuzzlib PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_options(salamander_config_fuzzlib PUBLIC -fsanitize=fuzzer,address,undefined)

foreach(t fuzz_config fuzz_set)
  add_executable(${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
  target_link_libraries(${t} PRIVATE salamander_config_fuzzlib)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined -Wall -Wextra -Werror)
endforeach()

# In the test suite: a fixed-seed 30 s run seeded with config/, then a replay of the corpus of
# every input that ever crashed (tests/fuzz/corpus/*/crash-*), kept forever.
set(_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)
file(GLOB_RECURSE _yaml ${PROJECT_SOURCE_DIR}/config/*.yaml)
file(MAKE_DIRECTORY ${_seed_dir}/config ${_seed_dir}/set)
file(COPY ${_yaml} DESTINATION ${_seed_dir}/config)
file(GLOB _cfg_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/config/*)
file(GLOB _set_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/set/*)
if(_cfg_corpus)
  file(COPY ${_cfg_corpus} DESTINATION ${_seed_dir}/config)
endif()
if(_set_corpus)
  file(COPY ${_set_corpus} DESTINATION ${_seed_dir}/set)
endif()
foreach(t config set)
  add_test(NAME fuzz_${t}_30s
    COMMAND fuzz_${t} -seed=1 -max_total_time=30 -rss_limit_mb=2048 -timeout=10
            -print_final_stats=1 ${CMAKE_CURRENT_BINARY_DIR}/work_${t} ${_seed_dir}/${t})
  add_test(NAME fuzz_${t}_corpus_replay
    COMMAND fuzz_${t} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz_${t}_30s fuzz_${t}_corpus_replay PROPERTIES LABELS fuzz TIMEOUT 300)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/work_${t})
endforeach()
