#include "rotafold/ui/workbench_actions.h"

#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QUndoStack>
#include <utility>

namespace rotafold::ui {

namespace {

QAction* makeAction(QMenu* menu, const QString& text, const char* name,
                    const QKeySequence& shortcut, const QString& tip) {
    QAction* action = menu->addAction(text);
    action->setObjectName(name);
    action->setShortcut(shortcut);
    action->setStatusTip(tip);
    action->setToolTip(tip);
    return action;
}

QString tr(const char* text) {
    return QMainWindow::tr(text);
}

}  // namespace

void WorkbenchActions::createFileEditAndMotionMenus(QMainWindow& window, QUndoStack& undoStack) {
    // File
    QMenu* file = window.menuBar()->addMenu(tr("&File"));
    newFromExample =
        makeAction(file, tr("&New from Example"), "NewFromExampleAction", QKeySequence::New,
                   tr("Start from the bundled origami sphere (6 segments)"));
    QMenu* others = file->addMenu(tr("New from Other E&xample"));
    others->setObjectName("ExamplesMenu");
    const std::pair<const char*, QString> bundled[] = {
        {"origami-sphere-6.rfold", tr("Origami Sphere (6 segments)")},
        {"lamp-shade-5.rfold", tr("Lamp Shade (5 segments, curved boundary creases)")},
        {"bowl-8.rfold", tr("Bowl (8 segments, arc rim)")},
    };
    for (const auto& [fileName, title] : bundled) {
        QAction* example = others->addAction(title);
        example->setObjectName(QString("Example:") + fileName);
        example->setData(QString(fileName));
        examples.push_back(example);
    }
    open = makeAction(file, tr("&Open…"), "OpenAction", QKeySequence::Open,
                      tr("Open a Rotafold project"));
    recentMenu = file->addMenu(tr("Open &Recent"));
    recentMenu->setObjectName("RecentMenu");
    save = makeAction(file, tr("&Save"), "SaveAction", QKeySequence::Save, tr("Save the project"));
    saveAs = makeAction(file, tr("Save &As…"), "SaveAsAction", QKeySequence::SaveAs,
                        tr("Save the project under a new name"));
    file->addSeparator();
    QMenu* imports = file->addMenu(tr("&Import"));
    imports->setObjectName("ImportMenu");
    importPrototype = makeAction(
        imports, tr("Research &Prototype Files…"), "ImportPrototypeAction", QKeySequence(),
        tr("A project from the research prototype's curve-parameter file (P*.txt) and its pose "
           "file (*_m2m3.txt)"));
    importRulingFile =
        makeAction(imports, tr("Prototype &Ruling File…"), "ImportRulingFileAction", QKeySequence(),
                   tr("Design the current frame by a ruling file of the research prototype"));
    exportFiles = makeAction(
        file, tr("&Export…"), "ExportAction", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E),
        tr("Export FOLD, meshes, the printable crease pattern, an animation, tables or the "
           "metrics chart"));
    file->addSeparator();
    quit = makeAction(file, tr("&Quit"), "QuitAction", QKeySequence::Quit, tr("Quit Rotafold"));
    quit->setMenuRole(QAction::QuitRole);

    // Edit
    QMenu* edit = window.menuBar()->addMenu(tr("&Edit"));
    undo = undoStack.createUndoAction(&window, tr("&Undo"));
    undo->setObjectName("UndoAction");
    undo->setShortcut(QKeySequence::Undo);
    redo = undoStack.createRedoAction(&window, tr("&Redo"));
    redo->setObjectName("RedoAction");
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    preferences =
        makeAction(edit, tr("&Preferences…"), "PreferencesAction", QKeySequence::Preferences,
                   tr("Autosave, playback and editing preferences"));
    if (preferences->shortcut().isEmpty()) {
        preferences->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Comma));
    }
    preferences->setMenuRole(QAction::PreferencesRole);

    // Motion
    QMenu* motion = window.menuBar()->addMenu(tr("&Motion"));
    addKeyFrame = makeAction(
        motion, tr("&Add Key Frame"), "AddKeyFrameAction", QKeySequence(Qt::CTRL | Qt::Key_K),
        tr("Make the current frame a key frame (its shape and pose as shown)"));
    removeKeyFrame = makeAction(motion, tr("&Remove Key Frame"), "RemoveKeyFrameAction",
                                QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_K),
                                tr("Remove the current key frame; its frames are interpolated "
                                   "again"));
    motion->addSeparator();
    optimisePose = makeAction(motion, tr("&Optimise Pose"), "OptimisePoseAction",
                              QKeySequence(Qt::CTRL | Qt::Key_J),
                              tr("Move the segment so that it meets its neighbours (this frame)"));
    optimiseShape = makeAction(
        motion, tr("Optimise &Shape of This Frame…"), "OptimiseShapeAction",
        QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_J),
        tr("Adjust the fold angle and torsion (and the pose) so that the segments meet, within "
           "bounds, keeping the rulings valid and the frame's mean fold"));
    generateMotion = makeAction(
        motion, tr("&Generate Motion…"), "GenerateMotionAction",
        QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_G),
        tr("Propose the whole motion from the flat and the final key frame: key frames with "
           "optimised shapes where frames miss the gap tolerances, break rulings or collide"));
    makeItFold = makeAction(
        motion, tr("Make It &Fold…"), "MakeItFoldAction",
        QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_M),
        tr("Search the crease patterns nearest to this one that close, to choose one from: for "
           "a design whose final state cannot close"));
    optimiseAllPoses = makeAction(
        motion, tr("Optimise Pose in A&ll Frames"), "OptimiseAllPosesAction",
        QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_J),
        tr("Optimise every key frame's pose and re-optimise every interpolated frame's"));
    highSampling = makeAction(motion, tr("Evaluate at &High Sampling"), "HighSamplingAction",
                              QKeySequence(Qt::CTRL | Qt::Key_R),
                              tr("Measure every frame at the export sampling (metrics chart)"));
    poseMode =
        makeAction(motion, tr("&Drag Moves Segment"), "PoseModeAction", QKeySequence(Qt::Key_M),
                   tr("Mouse drags in the 3D view move the segment instead of the camera "
                      "(or hold Ctrl): left rotates, right translates, Shift for the "
                      "third axis"));
    poseMode->setCheckable(true);
    motion->addSeparator();
    playPause = makeAction(motion, tr("&Play/Pause"), "PlayPauseAction",
                           QKeySequence(Qt::Key_Space), tr("Play the motion"));
    playPause->setText(tr("&Play"));
    nextFrame = makeAction(motion, tr("&Next Frame"), "NextFrameAction",
                           QKeySequence(Qt::Key_Right), tr("Step one frame forward"));
    previousFrame = makeAction(motion, tr("P&revious Frame"), "PreviousFrameAction",
                               QKeySequence(Qt::Key_Left), tr("Step one frame back"));
    nextKeyFrame = makeAction(motion, tr("Next &Key Frame"), "NextKeyFrameAction",
                              QKeySequence(Qt::Key_PageDown), tr("Jump to the next key frame"));
    previousKeyFrame =
        makeAction(motion, tr("Previous K&ey Frame"), "PreviousKeyFrameAction",
                   QKeySequence(Qt::Key_PageUp), tr("Jump to the previous key frame"));
    firstFrame = makeAction(motion, tr("&First Frame"), "FirstFrameAction",
                            QKeySequence(Qt::Key_Home), tr("Jump to the first frame"));
    lastFrame = makeAction(motion, tr("&Last Frame"), "LastFrameAction", QKeySequence(Qt::Key_End),
                           tr("Jump to the last frame"));
}

void WorkbenchActions::createViewAndHelpMenus(QMainWindow& window,
                                              const QList<QDockWidget*>& docks) {
    QMenu* view = window.menuBar()->addMenu(tr("&View"));
    int number = 1;
    for (QDockWidget* dock : docks) {
        QAction* toggle = dock->toggleViewAction();
        toggle->setObjectName(dock->objectName() + "Toggle");
        toggle->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_0 + number++)));
        view->addAction(toggle);
    }
    resetLayout = makeAction(view, tr("Reset &Layout"), "ResetLayoutAction", QKeySequence(),
                             tr("Put every pane back where it started"));
    view->addSeparator();
    resetCamera = makeAction(view, tr("&Reset Camera"), "ResetCameraAction",
                             QKeySequence(Qt::CTRL | Qt::Key_0),
                             tr("Look at the whole model from the default direction"));
    gapColours = makeAction(
        view, tr("&Gap Colours"), "GapColoursAction", QKeySequence(Qt::CTRL | Qt::Key_G),
        tr("Colour the boundary creases by the gap to the neighbouring segment (legend in mm) "
           "instead of mountain/valley"));
    gapColours->setCheckable(true);
    gapColours->setChecked(true);
    rulingsOnAll = makeAction(view, tr("Rulings on &All Segments"), "RulingsOnAllAction",
                              QKeySequence(), tr("Draw every segment's rulings"));
    rulingsOnAll->setCheckable(true);
    QMenu* others = view->addMenu(tr("&Other Segments"));
    otherSegments = new QActionGroup(&window);
    QAction** modes[] = {&othersSolid, &othersWireframe, &othersHidden};
    const std::pair<const char*, QString> names[] = {
        {"OthersSolidAction", tr("&Solid")},
        {"OthersWireframeAction", tr("&Wireframe")},
        {"OthersHiddenAction", tr("&Hidden (one segment)")}};
    for (int k = 0; k < 3; ++k) {
        QAction* mode = others->addAction(names[k].second);
        mode->setObjectName(names[k].first);
        mode->setCheckable(true);
        otherSegments->addAction(mode);
        *modes[k] = mode;
    }
    othersSolid->setChecked(true);
    othersHidden->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_U));
    othersHidden->setStatusTip(tr("Show only the highlighted segment (the paper's ONE mode)"));

    QMenu* help = window.menuBar()->addMenu(tr("&Help"));
    userGuide = makeAction(help, tr("&User Guide"), "UserGuideAction", QKeySequence::HelpContents,
                           tr("Open the user guide"));
    about = makeAction(help, tr("&About Rotafold"), "AboutAction", QKeySequence(),
                       tr("About Rotafold"));
}

}  // namespace rotafold::ui
