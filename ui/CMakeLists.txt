# rotafold::ui — the main window, docks and the VTK viewport. Only src/viewport_3d.cpp includes
# VTK headers.
add_library(rotafold_ui STATIC
    include/rotafold/ui/main_window.h
    include/rotafold/ui/viewport_3d.h
    src/main_window.cpp
    src/viewport_3d.cpp
    ${PROJECT_SOURCE_DIR}/resources/rotafold.qrc
)
add_library(rotafold::ui ALIAS rotafold_ui)
target_include_directories(rotafold_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rotafold_ui
    PUBLIC rotafold::model Qt6::Widgets Qt6::OpenGLWidgets
    PRIVATE Qt6::OpenGL ${VTK_LIBRARIES} rotafold_warnings)
# Without autoinit VTK's OpenGL factories are missing and the view renders all black.
vtk_module_autoinit(TARGETS rotafold_ui MODULES ${VTK_LIBRARIES})
