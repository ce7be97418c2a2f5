# Google Benchmark suite: speed targets are measured here, never asserted in tests.
add_executable(rotafold_bench segment_bench.cpp motion_generation_bench.cpp)
target_link_libraries(rotafold_bench PRIVATE rotafold::core benchmark::benchmark rotafold_warnings)
target_compile_definitions(rotafold_bench PRIVATE
    ROTAFOLD_REFERENCE_FILE="${PROJECT_SOURCE_DIR}/tests/data/reference/reference-motion-v1.rfold"
    # The sphere with its hand-made motion (the bundled example's before issue 19): the states
    # "dome" and "closed" every earlier measurement used.
    ROTAFOLD_EXAMPLE_FILE="${PROJECT_SOURCE_DIR}/tests/data/origami-sphere-6-handmade.rfold"
    ROTAFOLD_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/resources/examples")
if(BUILD_TESTING)
  # A smoke run so that the benchmarks keep building and running; the numbers are not checked.
  add_test(NAME bench.smoke COMMAND rotafold_bench --benchmark_filter=n:250|gapMetric|frame:2/n:41|motionIncremental
           --benchmark_min_time=0.01)
  set_tests_properties(bench.smoke PROPERTIES LABELS bench)
endif()

if(ROTAFOLD_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
  add_executable(rotafold_gui_bench gui_bench.cpp)
  target_link_libraries(rotafold_gui_bench PRIVATE rotafold::ui Qt6::Test Qt6::OpenGL
                        benchmark::benchmark rotafold_warnings)
  target_compile_definitions(rotafold_gui_bench PRIVATE
      ROTAFOLD_EXAMPLE_FILE="${PROJECT_SOURCE_DIR}/tests/data/origami-sphere-6-handmade.rfold"
      ROTAFOLD_GUI_BINARY="$<TARGET_FILE:rotafold>")
  add_dependencies(rotafold_gui_bench rotafold)  # coldStartToFirstFrame starts it
  if(BUILD_TESTING)
    # Needs a display: the test suite runs under xvfb-run (packaging/run-tests.sh).
    add_test(NAME bench.gui_smoke COMMAND rotafold_gui_bench --benchmark_min_time=0.01
             --benchmark_filter=poseDragToRepaint/41|scrubToRepaint|coldStartToFirstFrame)
    set_tests_properties(bench.gui_smoke PROPERTIES LABELS "bench;ui")
  endif()
endif()

# Generate Motion over the seeded design corpus: the per-design table of docs/dev/TESTING.md.
add_executable(rotafold_corpus_report corpus_report.cpp)
set_target_properties(rotafold_corpus_report PROPERTIES AUTOMOC OFF)
target_link_libraries(rotafold_corpus_report PRIVATE rotafold::core Threads::Threads rotafold_warnings)
