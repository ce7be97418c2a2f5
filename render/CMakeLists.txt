# rotafold::render — the VTK scene of a frame (shared by the workbench's viewport and the
# offscreen renderer) and the animation encoders (giflib, FFmpeg). No Qt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
find_package(GIF REQUIRED)
find_package(X11 REQUIRED)
add_library(rotafold_render STATIC
    include/rotafold/render/animation_export.h
    include/rotafold/render/offscreen_renderer.h
    include/rotafold/render/segment_scene.h
    src/animation_export.cpp
    src/offscreen_renderer.cpp
    src/segment_scene.cpp
)
add_library(rotafold::render ALIAS rotafold_render)
set_target_properties(rotafold_render PROPERTIES AUTOMOC OFF AUTORCC OFF)
target_include_directories(rotafold_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rotafold_render
    PUBLIC rotafold::core
    PRIVATE ${VTK_LIBRARIES} PkgConfig::FFMPEG GIF::GIF X11::X11 rotafold_warnings)
# Without autoinit VTK's OpenGL factories are missing and renders come out black.
vtk_module_autoinit(TARGETS rotafold_render MODULES ${VTK_LIBRARIES})
