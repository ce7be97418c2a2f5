# rotafold::ui — the main window, its docks and the VTK viewport. Only src/viewport_3d.cpp
# includes VTK headers.
find_package(Qt6 6.4 REQUIRED COMPONENTS Charts)
add_library(rotafold_ui STATIC
    include/rotafold/ui/background_task.h
    include/rotafold/ui/control_panel.h
    include/rotafold/ui/crease_editor.h
    include/rotafold/ui/export_dialog.h
    include/rotafold/ui/main_window.h
    include/rotafold/ui/preferences_dialog.h
    include/rotafold/ui/workbench_actions.h
    include/rotafold/ui/search_options_dialogs.h
    include/rotafold/ui/prototype_import.h
    include/rotafold/ui/repair_dialog.h
    include/rotafold/ui/workbench_tasks.h
    include/rotafold/ui/metrics_chart.h
    include/rotafold/ui/parameter_graphs.h
    include/rotafold/ui/timeline.h
    include/rotafold/ui/viewport_3d.h
    src/background_task.cpp
    src/control_panel.cpp
    src/crease_editor.cpp
    src/export_dialog.cpp
    src/main_window.cpp
    src/preferences_dialog.cpp
    src/workbench_actions.cpp
    src/search_options_dialogs.cpp
    src/prototype_import.cpp
    src/repair_dialog.cpp
    src/workbench_tasks.cpp
    src/metrics_chart.cpp
    src/parameter_graphs.cpp
    src/profile_plot.cpp
    src/profile_plot.h
    src/timeline.cpp
    src/scene_flush_deferral.cpp
    src/scene_flush_deferral.h
    src/viewport_3d.cpp
    src/wrapped_text.cpp
    src/wrapped_text.h
    ${PROJECT_SOURCE_DIR}/resources/rotafold.qrc
)
add_library(rotafold::ui ALIAS rotafold_ui)
rotafold_precompile_headers(rotafold_ui <algorithm> <cmath> <functional> <optional> <vector>
                            <Eigen/Core> <QCheckBox> <QComboBox> <QDialog> <QFormLayout>
                            <QLabel> <QPushButton> <QSettings> <QSpinBox> <QString>
                            <QVBoxLayout> <QWidget>)
# The viewport includes VTK's OpenGL headers, which must come before any other OpenGL header.
set_source_files_properties(src/viewport_3d.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
target_include_directories(rotafold_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(rotafold_ui PRIVATE ROTAFOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ROTAFOLD_VERSION="${PROJECT_VERSION}")
target_link_libraries(rotafold_ui
    PUBLIC rotafold::model rotafold::render Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts
    PRIVATE Qt6::OpenGL ${VTK_LIBRARIES} rotafold_warnings)
# Without autoinit VTK's OpenGL factories are missing and the view renders all black.
vtk_module_autoinit(TARGETS rotafold_ui MODULES ${VTK_LIBRARIES})
