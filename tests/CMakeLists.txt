# Tests mirror the layers; ctest labels: core, model, ui, cli.
include(GoogleTest)
set(ROTAFOLD_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(ROTAFOLD_EXAMPLES_DIR ${PROJECT_SOURCE_DIR}/resources/examples)

add_library(rotafold_test_support STATIC core/test_support.cpp)
target_include_directories(rotafold_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotafold_test_support PUBLIC rotafold::core GTest::gtest
                      nlohmann_json::nlohmann_json)
target_compile_definitions(rotafold_test_support PUBLIC
    ROTAFOLD_TEST_DATA_DIR="${ROTAFOLD_TEST_DATA_DIR}"
    ROTAFOLD_EXAMPLES_DIR="${ROTAFOLD_EXAMPLES_DIR}")

add_executable(rotafold_core_tests
    core/pchip_test.cpp
    core/frenet_test.cpp
    core/crease_pattern_test.cpp
    core/segment_builder_test.cpp
    core/inverse_test.cpp
    core/degenerate_test.cpp
    core/gap_pose_test.cpp
)
target_link_libraries(rotafold_core_tests PRIVATE rotafold_test_support GTest::gtest_main
                      rotafold_warnings)
gtest_discover_tests(rotafold_core_tests PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
