# Fuzzing (issue 8). The checks are shared: the corpus and every input that ever crashed a
# fuzzer (regressions/) are replayed by an ordinary test in every build; the libFuzzer targets
# themselves need clang (the `fuzz` preset) and run for a bounded time in the test suite.
add_library(rotafold_fuzz_checks STATIC fuzz_checks.cpp)
set_target_properties(rotafold_fuzz_checks PROPERTIES AUTOMOC OFF)
target_include_directories(rotafold_fuzz_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotafold_fuzz_checks PUBLIC rotafold::core PRIVATE rotafold_warnings)

add_executable(rotafold_fuzz_replay_tests corpus_replay_test.cpp)
set_target_properties(rotafold_fuzz_replay_tests PROPERTIES AUTOMOC OFF)
target_compile_definitions(rotafold_fuzz_replay_tests PRIVATE
                           ROTAFOLD_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rotafold_fuzz_replay_tests PRIVATE rotafold_fuzz_checks GTest::gtest_main
                      rotafold_warnings)
gtest_discover_tests(rotafold_fuzz_replay_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz)

if(ROTAFOLD_FUZZ)
  set(ROTAFOLD_FUZZ_SECONDS 60 CACHE STRING "How long each fuzzer runs in the test suite [s]")
  foreach(target project_reader fold_importer prototype_reader)
    if(target STREQUAL "project_reader")
      set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/project)
    elseif(target STREQUAL "fold_importer")
      set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/fold)
    else()
      set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/prototype)
    endif()
    add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
    set_target_properties(${target}_fuzzer PROPERTIES AUTOMOC OFF)
    target_link_libraries(${target}_fuzzer PRIVATE rotafold_fuzz_checks rotafold_warnings)
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    # New inputs go to a corpus in the build tree (the first folder); the seeds are only read.
    # A crash leaves its input as build/fuzz/tests/fuzz/<target>-crash-<sha1>: copy it to
    # regressions/ and fix the code.
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-${target})
    add_test(NAME fuzz.${target}
             COMMAND ${target}_fuzzer -max_total_time=${ROTAFOLD_FUZZ_SECONDS} -timeout=20
                     -rss_limit_mb=4096 -print_final_stats=1
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${target}-
                     ${CMAKE_CURRENT_BINARY_DIR}/corpus-${target} ${seeds})
    math(EXPR timeout "${ROTAFOLD_FUZZ_SECONDS} + 300")
    set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
  endforeach()
endif()
