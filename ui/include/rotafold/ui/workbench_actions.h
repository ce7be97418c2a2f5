#pragma once
// Every action of the workbench's menus as a named member. WorkbenchActions builds the menus
// (texts, shortcuts, tips, and object names that the saved layout and the toolbars use);
// MainWindow connects each action to what it does. Nothing looks an action up by its name.

#include <QList>
#include <QString>

class QAction;
class QActionGroup;
class QDockWidget;
class QMainWindow;
class QMenu;
class QUndoStack;

namespace rotafold::ui {

struct WorkbenchActions {
    // File
    QAction* newFromExample = nullptr;
    QList<QAction*> examples;  // the other bundled examples; data(): the example's file name
    QAction* open = nullptr;
    QMenu* recentMenu = nullptr;
    QAction* save = nullptr;
    QAction* saveAs = nullptr;
    QAction* exportFiles = nullptr;
    QAction* importPrototype = nullptr;   // File ▸ Import ▸ Research Prototype Files…
    QAction* importRulingFile = nullptr;  // File ▸ Import ▸ Prototype Ruling File…
    QAction* quit = nullptr;
    // Edit: Undo and Redo carry the command's text ("Undo Change fold angle at point 3 of …").
    QAction* undo = nullptr;
    QAction* redo = nullptr;
    QAction* preferences = nullptr;
    // Motion
    QAction* addKeyFrame = nullptr;
    QAction* removeKeyFrame = nullptr;
    QAction* optimisePose = nullptr;
    QAction* optimiseShape = nullptr;
    QAction* generateMotion = nullptr;
    QAction* makeItFold = nullptr;
    QAction* optimiseAllPoses = nullptr;
    QAction* highSampling = nullptr;
    QAction* poseMode = nullptr;  // checkable: drags in the 3D view move the segment
    QAction* playPause = nullptr;
    QAction* nextFrame = nullptr;
    QAction* previousFrame = nullptr;
    QAction* nextKeyFrame = nullptr;
    QAction* previousKeyFrame = nullptr;
    QAction* firstFrame = nullptr;
    QAction* lastFrame = nullptr;
    // View (and a toggle per dock, Ctrl+1 …)
    QAction* resetLayout = nullptr;
    QAction* resetCamera = nullptr;
    QAction* gapColours = nullptr;          // checkable, on
    QAction* rulingsOnAll = nullptr;        // checkable
    QActionGroup* otherSegments = nullptr;  // exclusive: solid, wireframe, hidden
    QAction* othersSolid = nullptr;
    QAction* othersWireframe = nullptr;
    QAction* othersHidden = nullptr;
    // Help
    QAction* userGuide = nullptr;
    QAction* about = nullptr;

    // The File, Edit and Motion menus of `window` (the control panel shows Motion actions, so
    // they exist before its dock).
    void createFileEditAndMotionMenus(QMainWindow& window, QUndoStack& undoStack);
    // The View menu with a toggle for each of `docks`, and the Help menu.
    void createViewAndHelpMenus(QMainWindow& window, const QList<QDockWidget*>& docks);
};

}  // namespace rotafold::ui
