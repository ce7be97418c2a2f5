# Google Benchmark suite: speed targets are measured here, never asserted in tests.
add_executable(rotafold_bench segment_bench.cpp)
target_link_libraries(rotafold_bench PRIVATE rotafold::core benchmark::benchmark rotafold_warnings)
target_compile_definitions(rotafold_bench PRIVATE
    ROTAFOLD_REFERENCE_FILE="${PROJECT_SOURCE_DIR}/tests/data/reference/reference-motion-v1.rfold"
    ROTAFOLD_EXAMPLE_FILE="${PROJECT_SOURCE_DIR}/resources/examples/origami-sphere-6.rfold")
if(BUILD_TESTING)
  # A smoke run so that the benchmarks keep building and running; the numbers are not checked.
  add_test(NAME bench.smoke COMMAND rotafold_bench --benchmark_filter=n:250|gapMetric|frame:2/n:41|motionIncremental
           --benchmark_min_time=0.01)
  set_tests_properties(bench.smoke PROPERTIES LABELS bench)
endif()
