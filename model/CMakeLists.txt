# rotafold::model — the document the GUI drives: QObject signals, undo and autosave.
# Links Qt6::Core and Qt6::Gui only, never Widgets or VTK.
add_library(rotafold_model STATIC
    include/rotafold/model/document.h
    src/document.cpp
    src/document_rulings.cpp
    include/rotafold/model/frame_worker.h
    src/frame_worker.cpp
    include/rotafold/model/motion_scheduler.h
    src/motion_scheduler.cpp
    include/rotafold/model/recovery_store.h
    src/recovery_store.cpp
    src/commands/undo_macro.h
    src/commands/set_value_command.h
    src/commands/key_frame_commands.h
    src/commands/pattern_commands.h
    src/commands/motion_commands.h
    include/rotafold/model/page_painter.h
    src/page_painter.cpp
)
add_library(rotafold::model ALIAS rotafold_model)
target_include_directories(rotafold_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rotafold_model PUBLIC rotafold::core Qt6::Core Qt6::Gui
                      PRIVATE rotafold_warnings)
