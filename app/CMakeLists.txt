# Two thin executables: rotafold (GUI) and rotafold-cli (headless).
add_library(rotafold_cli_lib STATIC cli.cpp)
target_include_directories(rotafold_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rotafold_cli_lib PRIVATE ROTAFOLD_VERSION="${PROJECT_VERSION}")
target_link_libraries(rotafold_cli_lib PUBLIC rotafold::core rotafold::model
                      PRIVATE nlohmann_json::nlohmann_json rotafold_warnings)

if(ROTAFOLD_BUILD_GUI)
  # Animations render offscreen through VTK; a build without it says so.
  target_link_libraries(rotafold_cli_lib PRIVATE rotafold::render)
  target_compile_definitions(rotafold_cli_lib PRIVATE ROTAFOLD_HAVE_RENDER=1)
endif()

add_executable(rotafold-cli cli_main.cpp)
target_link_libraries(rotafold-cli PRIVATE rotafold_cli_lib rotafold_warnings)
install(TARGETS rotafold-cli RUNTIME DESTINATION bin COMPONENT applications)

if(ROTAFOLD_BUILD_GUI)
  add_executable(rotafold gui_main.cpp)
  target_link_libraries(rotafold PRIVATE rotafold::ui rotafold_warnings)
  target_compile_definitions(rotafold PRIVATE ROTAFOLD_VERSION="${PROJECT_VERSION}")
  install(TARGETS rotafold RUNTIME DESTINATION bin COMPONENT applications)
endif()
