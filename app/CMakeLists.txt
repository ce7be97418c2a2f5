# Two thin executables: rotafold (GUI) and rotafold-cli (headless), and their manual pages.

# The command-line tables and the help and manual-page writers: plain C++, so that the
# build-time manual-page tool links nothing else.
add_library(rotafold_program_spec STATIC program_spec.cpp gui_spec.cpp cli/cli_spec.cpp)
set_target_properties(rotafold_program_spec PROPERTIES AUTOMOC OFF)
target_include_directories(rotafold_program_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotafold_program_spec PRIVATE rotafold_warnings)

# rotafold-cli's commands, one file each (cli/), in a library the tests run in-process.
add_library(rotafold_cli_lib STATIC
    cli/cli.cpp
    cli/arguments.cpp
    cli/common.cpp
    cli/info.cpp
    cli/evaluate.cpp
    cli/optimize_pose.cpp
    cli/optimize_motion.cpp
    cli/repair.cpp
    cli/add_keyframe.cpp
    cli/export.cpp
    cli/rulings.cpp
    cli/import_prototype.cpp
)
target_include_directories(rotafold_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_compile_definitions(rotafold_cli_lib PRIVATE ROTAFOLD_VERSION="${PROJECT_VERSION}")
target_link_libraries(rotafold_cli_lib PUBLIC rotafold::core rotafold::model rotafold_program_spec
                      PRIVATE nlohmann_json::nlohmann_json rotafold_warnings)
rotafold_precompile_headers(rotafold_cli_lib <algorithm> <cmath> <filesystem> <iomanip> <ostream>
                            <string> <vector> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)

if(ROTAFOLD_BUILD_GUI)
  # Animations render offscreen through VTK; a build without it says so.
  target_link_libraries(rotafold_cli_lib PRIVATE rotafold::render)
  target_compile_definitions(rotafold_cli_lib PRIVATE ROTAFOLD_HAVE_RENDER=1)
endif()

add_executable(rotafold-cli cli/main.cpp)
target_link_libraries(rotafold-cli PRIVATE rotafold_cli_lib rotafold_warnings)
install(TARGETS rotafold-cli RUNTIME DESTINATION bin COMPONENT applications)

if(ROTAFOLD_BUILD_GUI)
  add_executable(rotafold gui_main.cpp)
  target_link_libraries(rotafold PRIVATE rotafold::ui rotafold_program_spec rotafold_warnings)
  target_compile_definitions(rotafold PRIVATE ROTAFOLD_VERSION="${PROJECT_VERSION}")
  install(TARGETS rotafold RUNTIME DESTINATION bin COMPONENT applications)
endif()

# The manual pages rotafold(1) and rotafold-cli(1), written from the same tables at build time
# and compressed as Debian wants them (gzip -9n: no name or time stamp, reproducible).
add_executable(make_manual_pages make_manual_pages.cpp)
set_target_properties(make_manual_pages PROPERTIES AUTOMOC OFF)
target_link_libraries(make_manual_pages PRIVATE rotafold_program_spec rotafold_warnings)
set(ROTAFOLD_MANUAL_DIR ${CMAKE_CURRENT_BINARY_DIR}/man)
set(ROTAFOLD_MANUAL_PAGES ${ROTAFOLD_MANUAL_DIR}/rotafold.1 ${ROTAFOLD_MANUAL_DIR}/rotafold-cli.1)
add_custom_command(
    OUTPUT ${ROTAFOLD_MANUAL_PAGES} ${ROTAFOLD_MANUAL_DIR}/rotafold.1.gz
           ${ROTAFOLD_MANUAL_DIR}/rotafold-cli.1.gz
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ROTAFOLD_MANUAL_DIR}
    COMMAND make_manual_pages ${ROTAFOLD_MANUAL_DIR} ${PROJECT_VERSION} ${ROTAFOLD_RELEASE_DATE}
    COMMAND gzip -9nkf ${ROTAFOLD_MANUAL_DIR}/rotafold.1 ${ROTAFOLD_MANUAL_DIR}/rotafold-cli.1
    DEPENDS make_manual_pages
    COMMENT "Writing the manual pages rotafold(1) and rotafold-cli(1)")
add_custom_target(manual_pages ALL DEPENDS ${ROTAFOLD_MANUAL_DIR}/rotafold.1.gz
                                           ${ROTAFOLD_MANUAL_DIR}/rotafold-cli.1.gz)
install(FILES ${ROTAFOLD_MANUAL_DIR}/rotafold-cli.1.gz
        DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT applications)
if(ROTAFOLD_BUILD_GUI)
  install(FILES ${ROTAFOLD_MANUAL_DIR}/rotafold.1.gz
          DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT applications)
endif()
