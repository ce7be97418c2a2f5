# Tests mirror the layers; ctest labels: core, model, ui, cli.
include(GoogleTest)
set(ROTAFOLD_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(ROTAFOLD_EXAMPLES_DIR ${PROJECT_SOURCE_DIR}/resources/examples)

add_subdirectory(fuzz)
if(ROTAFOLD_FUZZ)
  return()  # the fuzz build holds the fuzzers and their corpus replay only
endif()

add_library(rotafold_test_support STATIC core/test_support.cpp core/closure_oracle.cpp)
set_target_properties(rotafold_test_support PROPERTIES AUTOMOC OFF)
target_include_directories(rotafold_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotafold_test_support PUBLIC rotafold::core GTest::gtest
                      nlohmann_json::nlohmann_json)
target_compile_definitions(rotafold_test_support PUBLIC
    ROTAFOLD_TEST_DATA_DIR="${ROTAFOLD_TEST_DATA_DIR}"
    ROTAFOLD_EXAMPLES_DIR="${ROTAFOLD_EXAMPLES_DIR}"
    ROTAFOLD_EXAMPLE_FILE="${ROTAFOLD_EXAMPLES_DIR}/origami-sphere-6.rfold"
    # The sphere with the hand-made motion the bundled example had before issue 19: a fixed
    # fixture (8 key frames "flat", "dome", …, "closed") for the tests of editing and export.
    ROTAFOLD_HANDMADE_SPHERE_FILE="${ROTAFOLD_TEST_DATA_DIR}/origami-sphere-6-handmade.rfold")

add_executable(rotafold_core_tests
    core/pchip_test.cpp
    core/frenet_test.cpp
    core/fast_trig_test.cpp
    core/crease_pattern_test.cpp
    core/segment_builder_test.cpp
    core/inverse_test.cpp
    core/ruling_design_test.cpp
    core/prototype_files_test.cpp
    core/degenerate_test.cpp
    core/gap_pose_test.cpp
    core/pose_optimizer_test.cpp
    core/collision_test.cpp
    core/project_file_test.cpp
    core/curved_pattern_test.cpp
    core/keyframe_validity_test.cpp
    core/motion_test.cpp
    core/export_test.cpp
    core/sheet_mesh_test.cpp
    core/shape_optimizer_test.cpp
    core/seam_closure_test.cpp
    core/final_state_search_test.cpp
    core/repair_test.cpp
    core/motion_generator_test.cpp
    core/design_corpus_test.cpp
)
set_target_properties(rotafold_core_tests PROPERTIES AUTOMOC OFF)
rotafold_precompile_headers(rotafold_core_tests <algorithm> <cmath> <string> <vector>
                            <Eigen/Core> <Eigen/Geometry> <gtest/gtest.h>)
target_link_libraries(rotafold_core_tests PRIVATE rotafold_test_support GTest::gtest_main
                      rotafold_warnings)
gtest_discover_tests(rotafold_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# Issue 7's acceptance on the bundled designs (minutes): label acceptance. Not built in the
# sanitizer builds, which do not run it.
if(ROTAFOLD_SANITIZER STREQUAL "none")
  add_executable(rotafold_acceptance_tests core/motion_generation_acceptance_test.cpp
                 core/design_corpus_acceptance_test.cpp core/repair_acceptance_test.cpp)
  set_target_properties(rotafold_acceptance_tests PROPERTIES AUTOMOC OFF)
  target_link_libraries(rotafold_acceptance_tests PRIVATE rotafold_test_support
                        GTest::gtest_main rotafold_warnings)
  gtest_discover_tests(rotafold_acceptance_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS acceptance TIMEOUT 1800 PROCESSORS 2)
endif()

# The repository stands on its own: no file names a path outside it (docs/dev/MATH.md is the
# specification the code cites).
add_test(NAME repository.self_contained
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/self_contained_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repository.self_contained PROPERTIES LABELS packaging TIMEOUT 120)

if(ROTAFOLD_CORE_ONLY)
  return()  # the core alone: its tests above, nothing that needs Qt
endif()

add_executable(rotafold_cli_tests cli/cli_test.cpp cli/rulings_cli_test.cpp)
set_target_properties(rotafold_cli_tests PROPERTIES AUTOMOC OFF)
target_link_libraries(rotafold_cli_tests PRIVATE rotafold_test_support rotafold_cli_lib
                      GTest::gtest_main rotafold_warnings)
gtest_discover_tests(rotafold_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The real executable: exit codes as a user's script sees them.
add_test(NAME cli.binary.info COMMAND rotafold-cli info ${ROTAFOLD_EXAMPLES_DIR}/origami-sphere-6.rfold)
add_test(NAME cli.binary.usage COMMAND rotafold-cli)
add_test(NAME cli.binary.bad_input COMMAND rotafold-cli info ${ROTAFOLD_TEST_DATA_DIR}/bad/binary.rfold)
set_tests_properties(cli.binary.info PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "Key frames   8")
set_tests_properties(cli.binary.usage cli.binary.bad_input PROPERTIES LABELS cli WILL_FAIL TRUE)

# Other tools judge the exports: rabbit-ear reads every FOLD frame, the Khronos glTF validator
# checks the animations (node and the npm packages come from packaging/install-deps.sh).
add_test(NAME cli.exports_pass_other_tools
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/js/exports_test.sh $<TARGET_FILE:rotafold-cli>
                 ${ROTAFOLD_EXAMPLES_DIR}/origami-sphere-6.rfold)
set_tests_properties(cli.exports_pass_other_tools PROPERTIES LABELS cli TIMEOUT 600)

find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
add_executable(rotafold_model_tests model/document_test.cpp model/document_rulings_test.cpp)
target_link_libraries(rotafold_model_tests PRIVATE rotafold_test_support rotafold::model Qt6::Test
                      GTest::gtest_main rotafold_warnings)
gtest_discover_tests(rotafold_model_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS model)

# PDF and PNG pages need a QGuiApplication: its main runs it on the offscreen platform.
add_executable(rotafold_page_tests model/page_export_test.cpp)
target_link_libraries(rotafold_page_tests PRIVATE rotafold_test_support rotafold::model
                      GTest::gtest rotafold_warnings)
gtest_discover_tests(rotafold_page_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS model ENVIRONMENT QT_QPA_PLATFORM=offscreen)

if(ROTAFOLD_BUILD_GUI)
  # Under the sanitizers the tests that open a display keep every ASan and UBSan check but not
  # LeakSanitizer: Mesa's GL driver and Qt's platform plugins leave allocations at exit in
  # modules already unloaded by then (reported as "<unknown module>", so no suppression can name
  # them). Our own code's leaks are still found by the core, model and CLI tests.
  # (Keywords of gtest_discover_tests such as DISCOVERY_TIMEOUT go before PROPERTIES: after it
  # they end the property list and what follows them is silently dropped.)
  set(ROTAFOLD_DISPLAY_TEST_PROPERTIES TIMEOUT 120)
  if(NOT ROTAFOLD_SANITIZER STREQUAL "none")
    set(ROTAFOLD_DISPLAY_TEST_PROPERTIES TIMEOUT 300
        ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()

  # Mesh exports read back by VTK's readers (no display needed).
  add_executable(rotafold_mesh_readback_tests core/mesh_readback_test.cpp)
  set_target_properties(rotafold_mesh_readback_tests PROPERTIES AUTOMOC OFF)
  target_link_libraries(rotafold_mesh_readback_tests PRIVATE rotafold_test_support
                        VTK::IOGeometry VTK::IOPLY GTest::gtest_main rotafold_warnings)
  gtest_discover_tests(rotafold_mesh_readback_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS core)

  # Animations render offscreen: they need a display (Xvfb), like the GUI tests.
  find_package(GIF REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TEST_FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
  add_executable(rotafold_render_tests ui/animation_test.cpp)
  set_target_properties(rotafold_render_tests PROPERTIES AUTOMOC OFF)
  target_link_libraries(rotafold_render_tests PRIVATE rotafold_test_support rotafold::render
                        GIF::GIF PkgConfig::TEST_FFMPEG GTest::gtest_main rotafold_warnings)
  gtest_discover_tests(rotafold_render_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ui ${ROTAFOLD_DISPLAY_TEST_PROPERTIES})
  # Without a display the CLI says what to do instead of failing somewhere in OpenGL.
  add_test(NAME cli.animation_without_display
           COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY
                   $<TARGET_FILE:rotafold-cli> export ${ROTAFOLD_TEST_DATA_DIR}/export/tiny-sphere.rfold
                   -o ${CMAKE_CURRENT_BINARY_DIR}/no-display.gif)
  set_tests_properties(cli.animation_without_display PROPERTIES LABELS cli WILL_FAIL FALSE
                       PASS_REGULAR_EXPRESSION "needs a display.*xvfb-run")

  add_executable(rotafold_ui_tests ui/ui_test_main.cpp ui/viewport_test.cpp ui/workbench_test.cpp
                                   ui/rulings_mode_test.cpp ui/wrapped_text_test.cpp
                                   ui/profile_plot_test.cpp ui/repair_ui_test.cpp)
  target_link_libraries(rotafold_ui_tests PRIVATE rotafold_test_support rotafold::ui Qt6::Test
                        GTest::gtest rotafold_warnings)
  rotafold_precompile_headers(rotafold_ui_tests <algorithm> <cmath> <vector> <Eigen/Core>
                              <gtest/gtest.h> <QAction> <QApplication> <QTest>)
  # The widgets private to the UI library (ui/src) are tested directly.
  target_include_directories(rotafold_ui_tests PRIVATE ${PROJECT_SOURCE_DIR}/ui/src)
  # PRE_TEST: discovery at build time would start a QApplication where there is no display.
  gtest_discover_tests(rotafold_ui_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ui ${ROTAFOLD_DISPLAY_TEST_PROPERTIES})
  # Without a display the application says so and what to do, instead of Qt's abort.
  add_test(NAME ui.no_display
           COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
                   $<TARGET_FILE:rotafold> ${ROTAFOLD_EXAMPLES_DIR}/origami-sphere-6.rfold)
  set_tests_properties(ui.no_display PROPERTIES LABELS ui
                       PASS_REGULAR_EXPRESSION "no display found.*xvfb-run")
  # The application's --help is made from its option table (app/gui_spec.cpp), as rotafold(1).
  add_test(NAME ui.help_lists_options COMMAND rotafold --help)
  set_tests_properties(ui.help_lists_options PROPERTIES LABELS ui PASS_REGULAR_EXPRESSION
                       "--key-frame <KEY>.*--frame <K>.*--screenshots <FOLDER>.*--quit-after-first-frame")
  # Without a file the application opens the bundled example (a resource of the ui library):
  # the pictures of every pane are written and it exits 0. An error dialog would hang: timeout.
  add_test(NAME ui.opens_bundled_example
           COMMAND rotafold --frame 64 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
  set_tests_properties(ui.opens_bundled_example PROPERTIES LABELS ui TIMEOUT 90)
  # The start-up timing option quits once the 3D view has shown the segments.
  add_test(NAME ui.quits_after_first_frame
           COMMAND rotafold ${ROTAFOLD_EXAMPLES_DIR}/lamp-shade-5.rfold --quit-after-first-frame)
  set_tests_properties(ui.quits_after_first_frame PROPERTIES LABELS ui TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "first frame after [0-9.]+ ms")
  if(NOT ROTAFOLD_SANITIZER STREQUAL "none")
    set_tests_properties(ui.no_display ui.opens_bundled_example ui.quits_after_first_frame
                         cli.animation_without_display PROPERTIES ${ROTAFOLD_DISPLAY_TEST_PROPERTIES})
  endif()
endif()

# The Debian package: built with CPack from this build tree, unpacked into a scratch root and
# run from there (tests/packaging/). Not in sanitizer builds: their binaries are not shipped.
if(ROTAFOLD_BUILD_GUI AND ROTAFOLD_SANITIZER STREQUAL "none")
  add_test(NAME packaging.deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/deb_package_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(packaging.deb PROPERTIES LABELS packaging TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "^OK|\nOK")
endif()

