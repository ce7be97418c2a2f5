#include "rotafold/ui/main_window.h"

#include <algorithm>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDesktopServices>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QSettings>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>
#include <QUndoView>
#include <QUrl>
#include <memory>
#include <numbers>
#include <string_view>

#include "rotafold/crease_pattern_print.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/model/document.h"
#include "rotafold/model/page_painter.h"
#include "rotafold/motion.h"
#include "rotafold/project_file.h"
#include "rotafold/render/animation_export.h"
#include "rotafold/ui/background_task.h"
#include "rotafold/ui/control_panel.h"
#include "rotafold/ui/crease_editor.h"
#include "rotafold/ui/export_dialog.h"
#include "rotafold/ui/metrics_chart.h"
#include "rotafold/ui/parameter_graphs.h"
#include "rotafold/ui/timeline.h"
#include "rotafold/ui/viewport_3d.h"

// The bundled resources live in this static library: without registering them the linker may
// drop them, and ":/examples/…" does not exist (Q_INIT_RESOURCE must be outside a namespace).
static void registerBundledResources() {
    Q_INIT_RESOURCE(rotafold);
}

namespace rotafold::ui {

namespace {
const char* const kDefaultExample = "origami-sphere-6.rfold";
constexpr int kMaxRecentFiles = 8;
// Bumped when the set of docks changes, so that an old saved layout is not half applied.
constexpr int kLayoutVersion = 2;
}  // namespace

MainWindow::MainWindow(model::Document* document, QWidget* parent)
    : QMainWindow(parent), m_document(document) {
    registerBundledResources();
    setObjectName("MainWindow");
    setDockNestingEnabled(true);
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowNestedDocks |
                   QMainWindow::AllowTabbedDocks);
    resize(1400, 900);

    m_metrics = new QLabel;
    statusBar()->addPermanentWidget(m_metrics, 1);
    m_task = new BackgroundTask(statusBar(), this);

    createDocks();
    createActions();
    resetLayout();

    // The user's layout of the last session (QMainWindow needs objectNames on docks and bars).
    const QSettings settings;
    restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
    restoreState(settings.value("mainWindow/state").toByteArray(), kLayoutVersion);
    m_timeline->setFrameRate(settings.value("playback/framesPerSecond", 24).toInt());

    connect(m_document, &model::Document::projectReplaced, this, [this] {
        refreshKeyFrames();
        updateTitle();
        frameWholeMotion();
        if (!m_document->filePath().isEmpty()) {
            addRecentFile(m_document->filePath());
        }
    });
    connect(m_document, &model::Document::currentFrameChanged, this, [this] {
        const QSignalBlocker block(m_keyFrameSelector);
        m_keyFrameSelector->setCurrentIndex(m_document->currentKeyFrame());
        showCurrentFrame();
        updateActions();
    });
    // Every edit (and its undo) changes what the current frame shows.
    for (auto signal : {&model::Document::keyFrameAdded, &model::Document::keyFrameRemoved,
                        &model::Document::keyFrameChanged}) {
        connect(m_document, signal, this, [this] {
            refreshKeyFrames();
            showCurrentFrame();
            updateActions();
        });
    }
    for (auto signal :
         {&model::Document::patternChanged, &model::Document::motionSettingsChanged}) {
        connect(m_document, signal, this, &MainWindow::showCurrentFrame);
    }
    connect(m_document, &model::Document::modifiedChanged, this, &MainWindow::updateTitle);
    connect(m_document, &model::Document::filePathChanged, this, [this](const QString& path) {
        updateTitle();
        addRecentFile(path);
    });
    connect(m_document, &model::Document::autosaveFailed, this, [this](const QString& message) {
        statusBar()->showMessage(tr("Autosave failed: %1").arg(message), 10000);
    });
    updateTitle();
}

MainWindow::~MainWindow() = default;

QDockWidget* MainWindow::addPane(QWidget* pane, const QString& title, const QString& name) {
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name);
    dock->setWidget(pane);
    dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                      QDockWidget::DockWidgetClosable);
    m_docks.append(dock);
    return dock;
}

void MainWindow::createDocks() {
    m_viewport = new Viewport3D;
    m_viewport->setObjectName("Viewport3D");
    m_viewportDock = addPane(m_viewport, tr("3D view"), "Viewport3DDock");
    m_creaseEditor = new CreaseEditor(m_document);
    addPane(m_creaseEditor, tr("Crease editor"), "CreaseEditorDock");
    m_graphs = new ParameterGraphs(m_document);
    addPane(m_graphs, tr("Parameter graphs"), "ParameterGraphsDock");
    m_timeline = new Timeline(m_document);
    addPane(m_timeline, tr("Timeline"), "TimelineDock");
    m_metricsChart = new MetricsChart(m_document);
    addPane(m_metricsChart, tr("Metrics"), "MetricsDock");
    m_undoView = new QUndoView(m_document->undoStack());
    m_undoView->setObjectName("UndoView");
    m_undoView->setEmptyLabel(tr("<opened>"));
    m_undoView->setCleanIcon(style()->standardIcon(QStyle::SP_DialogSaveButton));
    addPane(m_undoView, tr("History"), "UndoHistoryDock");
    // The 3D view is the main pane: the window has no central widget, every pane is a dock.
    setCentralWidget(nullptr);

    auto confirm = [this](int frame) { return confirmNewKeyFrame(frame); };
    m_graphs->setConfirmNewKeyFrame(confirm);
    connect(m_graphs, &ParameterGraphs::statusMessage, this, &MainWindow::showStatusMessage);
    connect(m_creaseEditor->canvas(), &CreaseCanvas::statusMessage, this,
            &MainWindow::showStatusMessage);

    // Pose dragging in the 3D view: one gesture, one undo step (with the new key frame when the
    // frame was interpolated); the clones follow because they are drawn from the one pose.
    connect(m_viewport, &Viewport3D::poseDragStarted, this, [this] {
        m_poseDragKey = -1;
        if (m_document->keyFrameCount() == 0 || (m_document->currentKeyFrame() < 0 &&
                                                 !confirmNewKeyFrame(m_document->currentFrame()))) {
            return;
        }
        m_poseGesture.emplace(*m_document);
        try {
            m_poseDragKey = m_document->editableKeyFrame();
        } catch (const Error& error) {
            m_poseGesture.reset();
            statusBar()->showMessage(
                tr("Cannot move this frame: %1").arg(QString::fromStdString(error.what())), 8000);
        }
    });
    connect(m_viewport, &Viewport3D::poseDragged, this, [this](const SegmentPose& pose) {
        if (m_poseDragKey < 0) {
            return;
        }
        try {
            m_document->setPose(m_poseDragKey, pose);
        } catch (const Error& error) {
            statusBar()->showMessage(QString::fromStdString(error.what()), 5000);
        }
    });
    connect(m_viewport, &Viewport3D::poseDragFinished, this, [this] {
        if (m_poseDragKey >= 0) {
            m_poseGesture.reset();
            const FrameEvaluation& e = m_document->currentEvaluation();
            statusBar()->showMessage(tr("Segment moved: mean gap %1 mm").arg(e.gap.mean, 0, 'f', 3),
                                     5000);
        }
        m_poseDragKey = -1;
    });
}

void MainWindow::resetLayout() {
    for (QDockWidget* dock : m_docks) {
        dock->setFloating(false);
        dock->show();
        removeDockWidget(dock);
        dock->show();
    }
    auto dockOf = [](QWidget* pane) { return qobject_cast<QDockWidget*>(pane->parentWidget()); };
    QDockWidget* crease = dockOf(m_creaseEditor);
    QDockWidget* graphs = dockOf(m_graphs);
    QDockWidget* timeline = dockOf(m_timeline);
    QDockWidget* metrics = dockOf(m_metricsChart);
    QDockWidget* history = dockOf(m_undoView);
    // The control panel is made with the Motion menu's actions, after the other panes.
    QDockWidget* control = m_controlPanel ? dockOf(m_controlPanel) : nullptr;
    // The paper's four panes on top — the 3D view large, the crease editor over the graphs
    // beside it, the control panel (with the history) on the right — the timeline and the
    // metrics chart across the bottom.
    addDockWidget(Qt::LeftDockWidgetArea, m_viewportDock);
    addDockWidget(Qt::RightDockWidgetArea, crease);
    splitDockWidget(crease, control ? control : history, Qt::Horizontal);
    splitDockWidget(crease, graphs, Qt::Vertical);
    if (control) {
        tabifyDockWidget(control, history);
        control->raise();
    }
    addDockWidget(Qt::BottomDockWidgetArea, timeline);
    splitDockWidget(timeline, metrics, Qt::Vertical);
    resizeDocks({m_viewportDock, crease, control ? control : history},
                {width() * 45 / 100, width() * 28 / 100, width() * 27 / 100}, Qt::Horizontal);
    resizeDocks({crease, graphs}, {250, 290}, Qt::Vertical);
    resizeDocks({timeline, metrics}, {80, 230}, Qt::Vertical);
}

QList<QDockWidget*> MainWindow::docks() const {
    return m_docks;
}

QAction* MainWindow::action(const QString& objectName) const {
    return findChild<QAction*>(objectName);
}

void MainWindow::createActions() {
    auto make = [this](QMenu* menu, const QString& text, const char* name,
                       const QKeySequence& shortcut, const QString& tip, auto slot) {
        QAction* a = menu->addAction(text);
        a->setObjectName(name);
        a->setShortcut(shortcut);
        a->setStatusTip(tip);
        a->setToolTip(tip);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };

    // File
    QMenu* file = menuBar()->addMenu(tr("&File"));
    make(file, tr("&New from Example"), "NewFromExampleAction", QKeySequence::New,
         tr("Start from the bundled origami sphere (6 segments)"), [this] {
             if (maybeSave()) {
                 newFromExample();
             }
         });
    QMenu* examples = file->addMenu(tr("New from Other E&xample"));
    examples->setObjectName("ExamplesMenu");
    const std::pair<const char*, QString> bundled[] = {
        {"origami-sphere-6.rfold", tr("Origami Sphere (6 segments)")},
        {"lamp-shade-5.rfold", tr("Lamp Shade (5 segments, curved boundary creases)")},
        {"bowl-8.rfold", tr("Bowl (8 segments, arc rim)")},
    };
    for (const auto& [fileName, title] : bundled) {
        QAction* example = examples->addAction(title);
        example->setObjectName(QString("Example:") + fileName);
        connect(example, &QAction::triggered, this, [this, name = QString(fileName)] {
            if (maybeSave()) {
                newFromExample(name);
            }
        });
    }
    QAction* open = make(file, tr("&Open…"), "OpenAction", QKeySequence::Open,
                         tr("Open a Rotafold project"), [this] {
                             if (!maybeSave()) {
                                 return;
                             }
                             const QString path = QFileDialog::getOpenFileName(
                                 this, tr("Open Rotafold project"), QString(),
                                 tr("Rotafold projects and FOLD exports (*.rfold *.fold);;"
                                    "Rotafold projects (*.rfold);;"
                                    "FOLD files exported by Rotafold (*.fold);;All files (*)"));
                             if (!path.isEmpty()) {
                                 openFile(path);
                             }
                         });
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    m_recentMenu->setObjectName("RecentMenu");
    refreshRecentFiles();
    QAction* save = make(file, tr("&Save"), "SaveAction", QKeySequence::Save,
                         tr("Save the project"), [this] { saveProject(false); });
    make(file, tr("Save &As…"), "SaveAsAction", QKeySequence::SaveAs,
         tr("Save the project under a new name"), [this] { saveProject(true); });
    file->addSeparator();
    make(file, tr("&Export…"), "ExportAction", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E),
         tr("Export FOLD, meshes, the printable crease pattern, an animation, tables or the "
            "metrics chart"),
         [this] { exportProject(); });
    file->addSeparator();
    QAction* quit = make(file, tr("&Quit"), "QuitAction", QKeySequence::Quit, tr("Quit Rotafold"),
                         [] { QApplication::closeAllWindows(); });
    quit->setMenuRole(QAction::QuitRole);

    // Edit: Undo/Redo carry the command's text ("Undo Change fold angle at point 3 of …").
    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = m_document->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setObjectName("UndoAction");
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = m_document->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setObjectName("RedoAction");
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    QAction* preferences =
        make(edit, tr("&Preferences…"), "PreferencesAction", QKeySequence::Preferences,
             tr("Autosave, playback and editing preferences"), [this] { showPreferences(); });
    if (preferences->shortcut().isEmpty()) {
        preferences->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Comma));
    }
    preferences->setMenuRole(QAction::PreferencesRole);

    // Motion (before the docks' control panel, which shows some of these as buttons).
    QMenu* motion = menuBar()->addMenu(tr("&Motion"));
    QAction* addKey = make(
        motion, tr("&Add Key Frame"), "AddKeyFrameAction", QKeySequence(Qt::CTRL | Qt::Key_K),
        tr("Make the current frame a key frame (its shape and pose as shown)"), [this] {
            try {
                m_document->addFrameAsKeyFrame(m_document->currentFrame());
            } catch (const Error& error) {
                showError(tr("Cannot add a key frame here."), QString::fromStdString(error.what()));
            }
        });
    make(motion, tr("&Remove Key Frame"), "RemoveKeyFrameAction",
         QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_K),
         tr("Remove the current key frame; its frames are interpolated again"), [this] {
             try {
                 m_document->removeKeyFrame(m_document->currentKeyFrame());
             } catch (const Error& error) {
                 showError(tr("Cannot remove this key frame."),
                           QString::fromStdString(error.what()));
             }
         });
    motion->addSeparator();
    QAction* optimise =
        make(motion, tr("&Optimise Pose"), "OptimisePoseAction", QKeySequence(Qt::CTRL | Qt::Key_J),
             tr("Move the segment so that it meets its neighbours (this frame)"),
             [this] { optimisePoseOfCurrentFrame(); });
    QAction* optimiseShape = make(
        motion, tr("Optimise &Shape of This Frame…"), "OptimiseShapeAction",
        QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_J),
        tr("Adjust the fold angle and torsion (and the pose) so that the segments meet, within "
           "bounds, keeping the rulings valid and the frame's mean fold"),
        [this] {
            ShapeOptimizerOptions options = rememberedShapeOptions();
            if (askShapeOptions(options) && !optimiseShapeOfCurrentFrame(options)) {
                showError(tr("The shape optimisation cannot start now."),
                          tr("Another long task is running; wait for it or cancel it."));
            }
        });
    QAction* generate =
        make(motion, tr("&Generate Motion…"), "GenerateMotionAction",
             QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_G),
             tr("Propose the whole motion from the flat and the final key frame: key frames with "
                "optimised shapes where frames miss the gap tolerances, break rulings or collide"),
             [this] {
                 MotionGenerationOptions options = rememberedGenerationOptions();
                 if (askGenerationOptions(options) && !generateMotion(options)) {
                     showError(tr("The motion generation cannot start now."),
                               tr("It needs two key frames, and no other long task running."));
                 }
             });
    QAction* optimiseAll =
        make(motion, tr("Optimise Pose in A&ll Frames"), "OptimiseAllPosesAction",
             QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_J),
             tr("Optimise every key frame's pose and re-optimise every interpolated frame's"),
             [this] { optimisePoseInAllFrames(); });
    QAction* high = make(motion, tr("Evaluate at &High Sampling"), "HighSamplingAction",
                         QKeySequence(Qt::CTRL | Qt::Key_R),
                         tr("Measure every frame at the export sampling (metrics chart)"),
                         [this] { evaluateAtHighSampling(); });
    m_poseModeAction =
        make(motion, tr("&Drag Moves Segment"), "PoseModeAction", QKeySequence(Qt::Key_M),
             tr("Mouse drags in the 3D view move the segment instead of the camera "
                "(or hold Ctrl): left rotates, right translates, Shift for the "
                "third axis"),
             [] {});
    m_poseModeAction->setCheckable(true);
    connect(m_poseModeAction, &QAction::toggled, m_viewport, &Viewport3D::setPoseDragMode);
    motion->addSeparator();
    QAction* play = make(motion, tr("&Play/Pause"), "PlayPauseAction", QKeySequence(Qt::Key_Space),
                         tr("Play the motion"), [this] { m_timeline->togglePlay(); });
    connect(m_timeline, &Timeline::playingChanged, play,
            [play](bool playing) { play->setText(playing ? tr("&Pause") : tr("&Play")); });
    play->setText(tr("&Play"));
    make(motion, tr("&Next Frame"), "NextFrameAction", QKeySequence(Qt::Key_Right),
         tr("Step one frame forward"), [this] { m_timeline->stepFrames(1); });
    make(motion, tr("P&revious Frame"), "PreviousFrameAction", QKeySequence(Qt::Key_Left),
         tr("Step one frame back"), [this] { m_timeline->stepFrames(-1); });
    make(motion, tr("Next &Key Frame"), "NextKeyFrameAction", QKeySequence(Qt::Key_PageDown),
         tr("Jump to the next key frame"), [this] { m_timeline->jumpToKeyFrame(1); });
    make(motion, tr("Previous K&ey Frame"), "PreviousKeyFrameAction", QKeySequence(Qt::Key_PageUp),
         tr("Jump to the previous key frame"), [this] { m_timeline->jumpToKeyFrame(-1); });
    make(motion, tr("&First Frame"), "FirstFrameAction", QKeySequence(Qt::Key_Home),
         tr("Jump to the first frame"), [this] { m_timeline->jumpToEnd(-1); });
    make(motion, tr("&Last Frame"), "LastFrameAction", QKeySequence(Qt::Key_End),
         tr("Jump to the last frame"), [this] { m_timeline->jumpToEnd(1); });

    // The control panel needs the Motion actions.
    m_controlPanel = new ControlPanel(
        m_document, {optimise, optimiseShape, generate, optimiseAll, high, addKey});
    m_controlPanel->setConfirmNewKeyFrame([this](int frame) { return confirmNewKeyFrame(frame); });
    connect(m_controlPanel, &ControlPanel::statusMessage, this, &MainWindow::showStatusMessage);
    addPane(m_controlPanel, tr("Control panel"), "ControlPanelDock");

    // View
    QMenu* view = menuBar()->addMenu(tr("&View"));
    int number = 1;
    for (QDockWidget* dock : m_docks) {
        QAction* toggle = dock->toggleViewAction();
        toggle->setObjectName(dock->objectName() + "Toggle");
        toggle->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_0 + number++)));
        view->addAction(toggle);
    }
    make(view, tr("Reset &Layout"), "ResetLayoutAction", QKeySequence(),
         tr("Put every pane back where it started"), [this] { resetLayout(); });
    view->addSeparator();
    make(view, tr("&Reset Camera"), "ResetCameraAction", QKeySequence(Qt::CTRL | Qt::Key_0),
         tr("Look at the whole model from the default direction"),
         [this] { m_viewport->resetCamera(); });
    m_gapColoursAction =
        make(view, tr("&Gap Colours"), "GapColoursAction", QKeySequence(Qt::CTRL | Qt::Key_G),
             tr("Colour the boundary creases by the gap to the neighbouring segment (legend in mm) "
                "instead of mountain/valley"),
             [] {});
    m_gapColoursAction->setCheckable(true);
    m_gapColoursAction->setChecked(true);
    connect(m_gapColoursAction, &QAction::toggled, this, [this] { showCurrentFrame(); });
    m_rulingsOnAllAction = make(view, tr("Rulings on &All Segments"), "RulingsOnAllAction",
                                QKeySequence(), tr("Draw every segment's rulings"), [] {});
    m_rulingsOnAllAction->setCheckable(true);
    connect(m_rulingsOnAllAction, &QAction::toggled, this, [this] { showCurrentFrame(); });
    QMenu* others = view->addMenu(tr("&Other Segments"));
    m_othersGroup = new QActionGroup(this);
    const std::pair<const char*, QString> modes[] = {
        {"OthersSolidAction", tr("&Solid")},
        {"OthersWireframeAction", tr("&Wireframe")},
        {"OthersHiddenAction", tr("&Hidden (one segment)")}};
    for (const auto& [name, text] : modes) {
        QAction* a = others->addAction(text);
        a->setObjectName(name);
        a->setCheckable(true);
        m_othersGroup->addAction(a);
    }
    m_othersGroup->actions().first()->setChecked(true);
    m_othersGroup->actions().last()->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_U));
    m_othersGroup->actions().last()->setStatusTip(
        tr("Show only the highlighted segment (the paper's ONE mode)"));
    connect(m_othersGroup, &QActionGroup::triggered, this, [this] { showCurrentFrame(); });

    // Help
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    make(help, tr("&User Guide"), "UserGuideAction", QKeySequence::HelpContents,
         tr("Open the user guide"), [this] { openUserGuide(); });
    make(help, tr("&About Rotafold"), "AboutAction", QKeySequence(), tr("About Rotafold"), [this] {
        QMessageBox::about(this, tr("About Rotafold"),
                           tr("<b>Rotafold</b> %1<br>Folding motion of rotationally symmetric "
                              "curved-crease origami.<br>After Watanabe &amp; Mitani, "
                              "<i>Visualization of Folding Motion of Rotationally Symmetric "
                              "Curved Folding</i>.")
                               .arg(QApplication::applicationVersion()));
    });

    QToolBar* toolbar = addToolBar(tr("Main"));
    toolbar->setObjectName("KeyFrameToolBar");
    toolbar->addAction(open);
    toolbar->addAction(save);
    toolbar->addAction(undo);
    toolbar->addAction(redo);
    toolbar->addSeparator();
    toolbar->addWidget(new QLabel(tr(" Key frame: ")));
    m_keyFrameSelector = new QComboBox;
    m_keyFrameSelector->setObjectName("KeyFrameSelector");
    m_keyFrameSelector->setMinimumContentsLength(14);
    m_keyFrameSelector->setToolTip(tr("Jump to a key frame"));
    m_keyFrameSelector->setPlaceholderText(tr("(interpolated frame)"));
    toolbar->addWidget(m_keyFrameSelector);
    connect(m_keyFrameSelector, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (index >= 0) {
            m_document->setCurrentKeyFrame(index);
        }
    });
    toolbar->addSeparator();
    toolbar->addAction(play);
    toolbar->addAction(m_poseModeAction);
    toolbar->addAction(optimise);
    toolbar->addAction(addKey);
}

void MainWindow::showStatusMessage(const QString& message) {
    statusBar()->showMessage(message, 8000);
}

bool MainWindow::confirmNewKeyFrame(int frame) {
    if (!QSettings().value("editing/askBeforeNewKeyFrame", false).toBool()) {
        return true;
    }
    return QMessageBox::question(
               this, tr("Edit an interpolated frame"),
               tr("Frame %1 is interpolated. Make it a key frame to edit it?").arg(frame)) ==
           QMessageBox::Yes;
}

void MainWindow::optimisePoseOfCurrentFrame() {
    if (m_document->keyFrameCount() == 0 ||
        (m_document->currentKeyFrame() < 0 && !confirmNewKeyFrame(m_document->currentFrame()))) {
        return;
    }
    try {
        PoseOptimization result;
        {
            // The key frame it may make and the new pose: one undo step.
            const model::Document::Gesture gesture(*m_document);
            result = m_document->optimisePose(m_document->editableKeyFrame());
        }
        statusBar()->showMessage(tr("Pose optimised: mean gap %1 → %2 mm (%3)")
                                     .arg(result.gapBefore, 0, 'f', 4)
                                     .arg(result.gapAfter, 0, 'f', 4)
                                     .arg(QString::fromStdString(toString(result.stopReason))),
                                 10000);
    } catch (const Error& error) {
        showError(tr("The pose could not be optimised."), QString::fromStdString(error.what()));
    }
}

bool MainWindow::optimisePoseInAllFrames() {
    if (m_document->keyFrameCount() == 0) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    auto results = std::make_shared<std::vector<std::optional<PoseOptimization>>>();
    return m_task->start(
        tr("Optimising the pose of %n key frame(s)", nullptr, m_document->keyFrameCount()),
        [snapshot, results](const std::atomic<bool>& cancel, const BackgroundTask::Progress& p) {
            *results = optimiseKeyFramePoses(*snapshot, snapshot->editSampling, &cancel, p);
        },
        [this, snapshot, results](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                showError(tr("The poses could not be optimised."), error);
                return;
            }
            if (m_document->project().keyFrames != snapshot->keyFrames) {
                statusBar()->showMessage(
                    tr("The key frames changed while their poses were optimised: nothing "
                       "applied; run it again"),
                    10000);
                return;
            }
            if (cancelled) {
                // The finished key frames are applied; the others keep their poses.
                statusBar()->showMessage(tr("Cancelled: the finished key frames are applied"),
                                         10000);
            }
            try {
                m_document->applyOptimisedPoses(*results);
            } catch (const Error& e) {
                showError(tr("The poses could not be applied."), QString::fromStdString(e.what()));
            }
        });
}

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The shape-search options as QSettings keys of the current group (Optimise Shape of This
// Frame and Generate Motion keep theirs apart).
ShapeOptimizerOptions readShapeOptions(const QSettings& settings, ShapeOptimizerOptions options) {
    options.foldAngleMin =
        settings.value("foldAngleMinDeg", options.foldAngleMin / kDegree).toDouble() * kDegree;
    options.foldAngleMax =
        settings.value("foldAngleMaxDeg", options.foldAngleMax / kDegree).toDouble() * kDegree;
    options.torsionBound = settings.value("torsionBound", options.torsionBound).toDouble();
    options.smoothnessWeight =
        settings.value("smoothnessWeight", options.smoothnessWeight).toDouble();
    options.targetGap = settings.value("targetGap", options.targetGap).toDouble();
    options.maxEvaluations = settings.value("maxEvaluations", options.maxEvaluations).toInt();
    options.avoidCollisions = settings.value("avoidCollisions", options.avoidCollisions).toBool();
    return options;
}

void writeShapeOptions(QSettings& settings, const ShapeOptimizerOptions& options) {
    settings.setValue("foldAngleMinDeg", options.foldAngleMin / kDegree);
    settings.setValue("foldAngleMaxDeg", options.foldAngleMax / kDegree);
    settings.setValue("torsionBound", options.torsionBound);
    settings.setValue("smoothnessWeight", options.smoothnessWeight);
    settings.setValue("targetGap", options.targetGap);
    settings.setValue("maxEvaluations", options.maxEvaluations);
    settings.setValue("avoidCollisions", options.avoidCollisions);
}

QDoubleSpinBox* numberBox(double value, double lo, double hi, int decimals, const QString& suffix) {
    auto* box = new QDoubleSpinBox;
    box->setRange(lo, hi);
    box->setDecimals(decimals);
    box->setSuffix(suffix);
    box->setValue(value);
    return box;
}

// The rows of a form that edit the shape-search options; read() gives them back.
class ShapeOptionRows {
public:
    ShapeOptionRows(QFormLayout* form, const ShapeOptimizerOptions& options, bool withTarget)
        : m_options(options) {
        m_foldMin = numberBox(options.foldAngleMin / kDegree, -179.0, 179.0, 1, " °");
        m_foldMax = numberBox(options.foldAngleMax / kDegree, -179.0, 179.0, 1, " °");
        m_torsion = numberBox(options.torsionBound, 0.0001, 1.0, 4, " /mm");
        m_smooth = numberBox(options.smoothnessWeight, 0.0, 100.0, 4, QString());
        m_smooth->setToolTip(
            QObject::tr("Weight of the bending of the fold-angle and torsion profiles: larger "
                        "keeps them smoother, smaller lets the gap close further"));
        m_evaluations = new QSpinBox;
        m_evaluations->setRange(10, 100000);
        m_evaluations->setValue(options.maxEvaluations);
        m_collisions = new QCheckBox(QObject::tr("No collisions between the segments"));
        m_collisions->setChecked(options.avoidCollisions);
        form->addRow(QObject::tr("Fold angle from:"), m_foldMin);
        form->addRow(QObject::tr("Fold angle to:"), m_foldMax);
        form->addRow(QObject::tr("Torsion within ±:"), m_torsion);
        form->addRow(QObject::tr("Smoothness weight:"), m_smooth);
        if (withTarget) {
            m_target = numberBox(options.targetGap, 0.0, 100.0, 3, " mm");
            m_target->setToolTip(QObject::tr(
                "Stop as soon as the mean gap is this small (0: as small as possible)"));
            form->addRow(QObject::tr("Stop at mean gap:"), m_target);
        }
        form->addRow(QObject::tr("At most evaluations:"), m_evaluations);
        form->addRow(QString(), m_collisions);
    }

    ShapeOptimizerOptions read() const {
        ShapeOptimizerOptions chosen = m_options;
        chosen.foldAngleMin = m_foldMin->value() * kDegree;
        chosen.foldAngleMax = m_foldMax->value() * kDegree;
        chosen.torsionBound = m_torsion->value();
        chosen.smoothnessWeight = m_smooth->value();
        if (m_target) {
            chosen.targetGap = m_target->value();
        }
        chosen.maxEvaluations = m_evaluations->value();
        chosen.avoidCollisions = m_collisions->isChecked();
        return chosen;
    }

private:
    ShapeOptimizerOptions m_options;
    QDoubleSpinBox *m_foldMin, *m_foldMax, *m_torsion, *m_smooth, *m_target = nullptr;
    QSpinBox* m_evaluations;
    QCheckBox* m_collisions;
};

// OK (named `okText`) and Cancel at the bottom of `form`, wired to `dialog`.
void addDialogButtons(QDialog& dialog, QFormLayout* form, const QString& okText) {
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->button(QDialogButtonBox::Ok)->setText(okText);
    form->addRow(buttons);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
}

}  // namespace

bool MainWindow::optionsUsable(const std::function<void()>& validate) {
    try {
        validate();
        return true;
    } catch (const Error& error) {
        showError(tr("These options cannot be used."), QString::fromStdString(error.what()));
        return false;
    }
}

ShapeOptimizerOptions MainWindow::rememberedShapeOptions() {
    QSettings settings;
    settings.beginGroup("shapeOptimisation");
    ShapeOptimizerOptions options = readShapeOptions(settings, ShapeOptimizerOptions{});
    try {
        options.validate();
    } catch (const Error&) {
        options = ShapeOptimizerOptions{};  // a hand-edited setting out of range
    }
    return options;
}

bool MainWindow::askShapeOptions(ShapeOptimizerOptions& options) {
    QDialog dialog(this);
    dialog.setObjectName("ShapeOptimisationDialog");
    dialog.setWindowTitle(tr("Optimise Shape of This Frame"));
    auto* form = new QFormLayout(&dialog);
    const ShapeOptionRows rows(form, options, true);
    form->addRow(
        new QLabel(tr("The frame's mean fold angle is held and its rulings must stay "
                      "valid at the export sampling.")));
    addDialogButtons(dialog, form, tr("Optimise"));
    if (dialog.exec() != QDialog::Accepted) {
        return false;
    }
    const ShapeOptimizerOptions chosen = rows.read();
    if (!optionsUsable([&chosen] { chosen.validate(); })) {
        return false;
    }
    options = chosen;
    QSettings settings;
    settings.beginGroup("shapeOptimisation");
    writeShapeOptions(settings, chosen);
    return true;
}

MotionGenerationOptions MainWindow::rememberedGenerationOptions() {
    QSettings settings;
    settings.beginGroup("motionGeneration");
    MotionGenerationOptions options;
    options.meanGapTolerance =
        settings.value("meanGapTolerance", options.meanGapTolerance).toDouble();
    options.maxGapTolerance = settings.value("maxGapTolerance", options.maxGapTolerance).toDouble();
    options.maxKeyFrames = settings.value("maxKeyFrames", options.maxKeyFrames).toInt();
    options.gap = settings.value("materialGap", false).toBool() ? GapDefinition::Material
                                                                : GapDefinition::PointToPolyline;
    options.finalGlobalSamples =
        settings.value("finalGlobalSamples", options.finalGlobalSamples).toInt();
    options.finalLocalStarts = settings.value("finalLocalStarts", options.finalLocalStarts).toInt();
    options.finalMeanFoldTolerance =
        settings.value("finalMeanFoldTolerance", options.finalMeanFoldTolerance).toDouble();
    options.maxControlValues = settings.value("maxControlValues", options.maxControlValues).toInt();
    options.finalFoldMayMove =
        settings.value("finalFoldMayMove", options.finalFoldMayMove).toBool();
    options.verifyAtExportSampling =
        settings.value("verifyAtExportSampling", options.verifyAtExportSampling).toBool();
    options.shape = readShapeOptions(settings, options.shape);
    try {
        options.validate();
    } catch (const Error&) {
        options = MotionGenerationOptions{};
    }
    return options;
}

bool MainWindow::askGenerationOptions(MotionGenerationOptions& options) {
    QDialog dialog(this);
    dialog.setObjectName("MotionGenerationDialog");
    dialog.setWindowTitle(tr("Generate Motion"));
    auto* form = new QFormLayout(&dialog);
    form->addRow(new QLabel(
        tr("From the flat and the final key frame, key frames with optimised shapes are added "
           "where frames miss these tolerances; the motion replaces the key frames in one undo "
           "step.")));
    auto* mean = numberBox(options.meanGapTolerance, 0.001, 100.0, 3, " mm");
    mean->setObjectName("MeanGapTolerance");
    auto* max = numberBox(options.maxGapTolerance, 0.001, 100.0, 3, " mm");
    max->setObjectName("MaxGapTolerance");
    auto* keys = new QSpinBox;
    keys->setObjectName("MaxKeyFrames");
    keys->setRange(2, 64);
    keys->setValue(options.maxKeyFrames);
    auto* material = new QCheckBox(tr("Judge the material gap"));
    material->setObjectName("JudgeMaterialGap");
    material->setChecked(options.gap == GapDefinition::Material);
    material->setToolTip(
        tr("The tolerances judge, and the key frames close, the distance between the same point "
           "of paper as both segments place it, instead of the paper's metric (a boundary to the "
           "nearest point of its neighbour's)"));
    auto* contact = new QLabel(tr("Faces crossing by less than the paper's thickness, %1 mm (set "
                                  "under Motion), touch rather than collide.")
                                   .arg(m_document->project().motion.paperThickness));
    contact->setObjectName("GenerationContact");
    auto* exportSampling = new QCheckBox(tr("Check every frame at the export sampling"));
    exportSampling->setChecked(options.verifyAtExportSampling);
    auto* finalSamples = new QSpinBox;
    finalSamples->setObjectName("FinalGlobalSamples");
    finalSamples->setRange(0, 10000);
    finalSamples->setValue(options.finalGlobalSamples);
    finalSamples->setToolTip(
        tr("Start shapes the final state's search measures before its local searches (0: only "
           "the design's own)"));
    auto* finalStarts = new QSpinBox;
    finalStarts->setObjectName("FinalLocalStarts");
    finalStarts->setRange(1, 100);
    finalStarts->setValue(options.finalLocalStarts);
    auto* finalFold = numberBox(options.finalMeanFoldTolerance / kDegree, 0.0, 90.0, 1, " °");
    finalFold->setObjectName("FinalMeanFoldTolerance");
    finalFold->setToolTip(
        tr("How far the final state's mean fold angle may move from the "
           "design's to close the seam"));
    auto* mayMove =
        new QCheckBox(tr("Fold to where the seam closes when it does not close near this fold"));
    mayMove->setObjectName("FinalFoldMayMove");
    mayMove->setChecked(options.finalFoldMayMove);
    mayMove->setToolTip(
        tr("A final key frame's fold is a guess: when no shape near it closes the seam, look for "
           "the mean fold at which it closes (without the segments passing through each other) "
           "and fold the final key frame there; otherwise it keeps its fold and the result says "
           "where it would close"));
    auto* controlValues = new QSpinBox;
    controlValues->setObjectName("MaxControlValues");
    controlValues->setRange(0, 41);
    controlValues->setValue(options.maxControlValues);
    controlValues->setToolTip(
        tr("While the final seam stays open the fold-angle and torsion control values are raised "
           "two at a time up to this (0: never)"));
    form->addRow(tr("Mean gap of every frame at most:"), mean);
    form->addRow(tr("Largest gap at most:"), max);
    form->addRow(tr("At most key frames:"), keys);
    form->addRow(QString(), material);
    form->addRow(QString(), exportSampling);
    form->addRow(contact);
    form->addRow(new QLabel(tr("The final state's search:")));
    form->addRow(tr("Start shapes:"), finalSamples);
    form->addRow(tr("Local searches:"), finalStarts);
    form->addRow(tr("Mean fold within ±:"), finalFold);
    form->addRow(QString(), mayMove);
    form->addRow(tr("Control values up to:"), controlValues);
    form->addRow(new QLabel(tr("Each key frame's shape search:")));
    const ShapeOptionRows rows(form, options.shape, false);
    addDialogButtons(dialog, form, tr("Generate"));
    if (dialog.exec() != QDialog::Accepted) {
        return false;
    }
    MotionGenerationOptions chosen = options;
    chosen.meanGapTolerance = mean->value();
    chosen.maxGapTolerance = max->value();
    chosen.maxKeyFrames = keys->value();
    chosen.gap = material->isChecked() ? GapDefinition::Material : GapDefinition::PointToPolyline;
    chosen.verifyAtExportSampling = exportSampling->isChecked();
    chosen.finalGlobalSamples = finalSamples->value();
    chosen.finalLocalStarts = finalStarts->value();
    chosen.finalMeanFoldTolerance = finalFold->value() * kDegree;
    chosen.maxControlValues = controlValues->value();
    chosen.finalFoldMayMove = mayMove->isChecked();
    chosen.shape = rows.read();
    if (!optionsUsable([&chosen] { chosen.validate(); })) {
        return false;
    }
    options = chosen;
    QSettings settings;
    settings.beginGroup("motionGeneration");
    settings.setValue("meanGapTolerance", chosen.meanGapTolerance);
    settings.setValue("maxGapTolerance", chosen.maxGapTolerance);
    settings.setValue("maxKeyFrames", chosen.maxKeyFrames);
    settings.setValue("materialGap", chosen.gap == GapDefinition::Material);
    settings.setValue("finalGlobalSamples", chosen.finalGlobalSamples);
    settings.setValue("finalLocalStarts", chosen.finalLocalStarts);
    settings.setValue("finalMeanFoldTolerance", chosen.finalMeanFoldTolerance);
    settings.setValue("maxControlValues", chosen.maxControlValues);
    settings.setValue("finalFoldMayMove", chosen.finalFoldMayMove);
    settings.setValue("verifyAtExportSampling", chosen.verifyAtExportSampling);
    writeShapeOptions(settings, chosen.shape);
    return true;
}

bool MainWindow::generateMotion(const MotionGenerationOptions& options) {
    if (m_document->keyFrameCount() < 2 || m_task->running()) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    // The curve the chart compares with afterwards: the motion as it is now.
    auto before = std::make_shared<std::vector<double>>();
    for (const FrameResult& frame : m_document->motionFrames()) {
        before->push_back(frame.evaluation.gap.mean);
    }
    auto result = std::make_shared<MotionGeneration>();
    return m_task->start(
        tr("Generating the motion"),
        [snapshot, options, result](const std::atomic<bool>& cancel,
                                    const BackgroundTask::Progress& progress) {
            MotionGenerationOptions run = options;
            run.progress = progress;
            *result = rotafold::generateMotion(*snapshot, run, &cancel);
        },
        [this, snapshot, before, result, options](bool cancelled, const QString& error) {
            // Not blocking: the motion is there to look at while the note is read.
            auto generationNote = [this](const QString& text, const char* name) {
                auto* note = new QMessageBox(QMessageBox::Information, tr("Generate Motion"), text,
                                             QMessageBox::Ok, this);
                note->setObjectName(name);
                note->setAttribute(Qt::WA_DeleteOnClose);
                return note;
            };
            if (!error.isEmpty()) {
                showError(tr("The motion could not be generated."), error);
                return;
            }
            if (cancelled || result->stop == MotionGenerationStop::Cancelled) {
                statusBar()->showMessage(tr("Motion generation cancelled: nothing changed"), 10000);
                return;
            }
            if (m_document->project() != *snapshot) {
                statusBar()->showMessage(tr("The project changed during the motion generation: "
                                            "nothing applied; run it again"),
                                         10000);
                return;
            }
            const QString summary = QString::fromStdString(result->summary());
            try {
                const QString text =
                    (result->gap == GapDefinition::Material
                         ? tr("Generate the motion (%1 key frames, worst mean material gap %2 mm)")
                         : tr("Generate the motion (%1 key frames, worst mean gap %2 mm)"))
                        .arg(result->project.keyFrames.size())
                        .arg(result->worstMeanGap, 0, 'f', 3);
                if (m_document->applyGeneratedMotion(result->project, text)) {
                    if (static_cast<int>(before->size()) == snapshot->motion.frameCount) {
                        m_metricsChart->setComparisonGaps(*before,
                                                          tr("mean gap before generation [mm]"));
                    }
                }
                statusBar()->showMessage(tr("Motion generated: %1").arg(summary), 30000);
                if (result->stop != MotionGenerationStop::WithinTolerance) {
                    // Which frames miss, and by how much: the worst few.
                    QString misses;
                    constexpr std::size_t kListed = 6;
                    for (std::size_t k = 0; k < std::min(kListed, result->misses.size()); ++k) {
                        const MotionGenerationMiss& miss = result->misses[k];
                        misses += (result->gap == GapDefinition::Material
                                       ? tr("\n  frame %1 (%2): mean material gap %3 mm, "
                                            "largest %4 mm")
                                       : tr("\n  frame %1 (%2): mean gap %3 mm, largest %4 mm"))
                                      .arg(miss.frame)
                                      .arg(QString::fromStdString(miss.why))
                                      .arg(miss.meanGap, 0, 'f', 3)
                                      .arg(miss.maxGap, 0, 'f', 3);
                        if (miss.collisionDepth > 0.0) {
                            misses += tr(", %1 mm deep").arg(miss.collisionDepth, 0, 'f', 3);
                        }
                    }
                    if (result->misses.size() > kListed) {
                        misses += tr("\n  … and %1 more").arg(result->misses.size() - kListed);
                    }
                    QMessageBox* note = generationNote(
                        tr("The generated motion does not meet every tolerance. It is applied "
                           "as the best found; refine it by hand or generate again with other "
                           "options (Edit ▸ Undo restores the motion from before).\n\n%1\n\n"
                           "Frames that miss:%2\n\nFinal state: %3")
                            .arg(summary, misses, QString::fromStdString(result->finalSearch)),
                        "MotionGenerationNote");
                    if (result->stop == MotionGenerationStop::KeyFrameLimit) {
                        // The limit was what stopped it: offer the same run with more room, from
                        // the motion just applied (its optimised final key frame is kept).
                        QPushButton* more =
                            note->addButton(tr("Allow %1 Key Frames").arg(options.maxKeyFrames + 4),
                                            QMessageBox::AcceptRole);
                        more->setObjectName("AllowMoreKeyFrames");
                        connect(more, &QPushButton::clicked, this, [this, options] {
                            MotionGenerationOptions wider = options;
                            wider.maxKeyFrames += 4;
                            generateMotion(wider);
                        });
                    }
                    note->open();
                } else if (result->finalFoldMoved) {
                    // It met the tolerances at another fold than the one asked: say so, since
                    // the shape is not the one the designer drew the final key frame for.
                    generationNote(
                        tr("The final key frame was folded to a mean fold of %1° (you asked for "
                           "%2°), where its seam closes: near your fold no shape closes it. "
                           "Edit ▸ Undo restores the motion from before; to keep your fold, turn "
                           "off \"Fold to where the seam closes\" in Generate Motion.\n\n%3")
                            .arg(result->finalMeanFold / kDegree, 0, 'f', 1)
                            .arg(result->askedFinalMeanFold / kDegree, 0, 'f', 1)
                            .arg(summary),
                        "FinalFoldMovedNote")
                        ->open();
                }
            } catch (const Error& e) {
                showError(tr("The generated motion could not be applied."),
                          QString::fromStdString(e.what()));
            }
        });
}

bool MainWindow::optimiseShapeOfCurrentFrame(const ShapeOptimizerOptions& options) {
    if (m_document->keyFrameCount() == 0 || m_task->running()) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    const int frame = m_document->currentFrame();
    const FrameResult start = m_document->currentFrameResult();
    auto result = std::make_shared<ShapeOptimization>();
    return m_task->start(
        tr("Optimising the shape of frame %1").arg(frame),
        [snapshot, start, options, result](const std::atomic<bool>& cancel,
                                           const BackgroundTask::Progress& progress) {
            ShapeOptimizerOptions run = options;
            run.progress = progress;
            run.pose.gapSamples = snapshot->editSampling.gapSamples;  // as the frame is measured
            run.collisions.contactTolerance = snapshot->motion.paperThickness;  // as it is shown
            const SegmentBuilder search = makeBuilder(*snapshot, snapshot->editSampling);
            const SegmentBuilder verification = makeBuilder(*snapshot, snapshot->exportSampling);
            *result =
                optimiseShape(search, start.state.fold, start.pose, run, &cancel, &verification);
        },
        [this, snapshot, frame, result](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                showError(tr("The shape could not be optimised."), error);
                return;
            }
            if (m_document->project() != *snapshot) {
                statusBar()->showMessage(tr("The project changed during the shape optimisation: "
                                            "nothing applied; run it again"),
                                         10000);
                return;
            }
            try {
                const bool applied = m_document->applyOptimisedShape(frame, *result);
                const QString summary = QString::fromStdString(result->summary());
                statusBar()->showMessage(
                    applied ? tr("Frame %1 optimised%2: %3")
                                  .arg(frame)
                                  .arg(cancelled ? tr(" (cancelled, the best so far)") : QString(),
                                       summary)
                            : tr("No better shape found for frame %1: %2").arg(frame).arg(summary),
                    20000);
            } catch (const Error& e) {
                showError(tr("The optimised shape could not be applied."),
                          QString::fromStdString(e.what()));
            }
        });
}

bool MainWindow::evaluateAtHighSampling() {
    if (m_document->keyFrameCount() == 0) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    auto gaps = std::make_shared<std::vector<double>>();
    return m_task->start(
        tr("Evaluating %1 frames at n = %2")
            .arg(snapshot->motion.frameCount)
            .arg(snapshot->exportSampling.creaseSamples),
        [snapshot, gaps](const std::atomic<bool>& cancel, const BackgroundTask::Progress& p) {
            MotionEvaluator evaluator;
            MotionEvaluationOptions options;
            options.sampling = snapshot->exportSampling;
            const MotionEvaluationReport report =
                evaluator.evaluate(*snapshot, options, &cancel, p);
            if (!report.cancelled) {
                for (const FrameResult& frame : evaluator.frames()) {
                    gaps->push_back(frame.evaluation.gap.mean);
                }
            }
        },
        [this, snapshot, gaps](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                showError(tr("The motion could not be evaluated."), error);
            } else if (!cancelled && m_document->project() == *snapshot) {
                m_metricsChart->setHighSamplingGaps(*gaps, snapshot->exportSampling.creaseSamples);
                statusBar()->showMessage(
                    tr("Largest mean gap at n = %1: %2 mm")
                        .arg(snapshot->exportSampling.creaseSamples)
                        .arg(*std::max_element(gaps->begin(), gaps->end()), 0, 'f', 4),
                    10000);
            }
        });
}

void MainWindow::exportProject() {
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    const QString filePath = m_document->filePath();
    const QString folder =
        filePath.isEmpty() ? QDir::homePath() : QFileInfo(filePath).absolutePath();
    const QString base = QFileInfo(m_document->displayName()).completeBaseName();
    ExportDialog dialog(folder, base, this);
    dialog.setRequest(ExportDialog::remembered(folder, base));
    if (dialog.exec() != QDialog::Accepted) {
        return;
    }
    const ExportRequest request = dialog.request();
    ExportDialog::remember(request);
    QString why;
    if (!startExport(request, &why)) {
        showError(tr("The export cannot start."), why);
    }
}

DisplayOptions MainWindow::displayOptions() const {
    DisplayOptions display;
    display.rulingsOnAll = m_rulingsOnAllAction->isChecked();
    const int mode =
        static_cast<int>(m_othersGroup->actions().indexOf(m_othersGroup->checkedAction()));
    display.others = static_cast<DisplayOptions::OtherSegments>(std::max(0, mode));
    return display;
}

bool MainWindow::startExport(const ExportRequest& request, QString* why) {
    auto refuse = [why](const QString& reason) {
        if (why) {
            *why = reason;
        }
        return false;
    };
    if (m_task->running()) {
        return refuse(tr("Another long task is running; wait for it or cancel it."));
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    const ExportJob job = exportJob(request, *snapshot, m_document->currentFrame());
    try {
        validate(job, *snapshot);  // before any work, with the reason
    } catch (const Error& error) {
        QString reason = QString::fromStdString(error.what());
        reason[0] = reason[0].toUpper();
        return refuse(reason + '.');
    }
    auto result = std::make_shared<ExportResult>();
    BackgroundTask::Work work = [snapshot, job, result](const std::atomic<bool>& cancel,
                                                        const BackgroundTask::Progress& progress) {
        *result = runExport(*snapshot, job, model::pageWriters(), &cancel, progress);
    };
    render::AnimationView view;
    if (request.fromCurrentView) {
        view.camera = m_viewport->cameraView();
    }
    view.display = displayOptions();
    view.gapColours = m_gapColoursAction->isChecked();
    return m_task->start(
        tr("Exporting %1").arg(QFileInfo(request.path).fileName()), std::move(work),
        [this, job, snapshot, result, view](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                showError(tr("The export failed; nothing was written."), error);
                return;
            }
            // A Cancel after the files were written came too late: they are reported as exported.
            if (cancelled && result->files.empty()) {
                statusBar()->showMessage(tr("Export cancelled: nothing written"), 10000);
                return;
            }
            if (job.kind == ExportKind::Animation) {
                renderAnimation(job, *snapshot, *result, view);
                return;
            }
            const QString shown = QString::fromStdString(result->files.front().string());
            const int count = static_cast<int>(result->files.size());
            statusBar()->showMessage(
                count == 1 ? tr("Exported %1").arg(shown)
                           : tr("Exported %n files: %1 …", nullptr, count).arg(shown),
                10000);
            emit exportFinished(count);
        });
}

// The evaluated frames drawn on the GUI thread (OpenGL lives there) by the render loop every
// animation export shares, with a progress dialog whose Cancel stops it.
void MainWindow::renderAnimation(const ExportJob& job, const Project& project,
                                 const ExportResult& evaluated,
                                 const render::AnimationView& view) {
    const int frames = static_cast<int>(evaluated.animationFrames.size());
    QProgressDialog progress(
        tr("Rendering %1…").arg(QString::fromStdString(job.path.filename().string())),
        tr("Cancel"), 0, frames, this);
    progress.setObjectName("AnimationProgress");
    progress.setWindowModality(Qt::WindowModal);
    progress.setMinimumDuration(300);
    try {
        render::OffscreenRenderer renderer(job.animation.width, job.animation.height);
        const auto files = render::writeAnimation(
            renderer, project, evaluated.animationFrames, evaluated.animationResults, job.path,
            job.animation, view, job.sampling.curveSegments, [&progress](int done, int) {
                progress.setValue(done);
                return !progress.wasCanceled();
            });
        progress.setValue(frames);
        statusBar()->showMessage(tr("Exported %1 (%n frame(s))", nullptr, frames)
                                     .arg(QString::fromStdString(files.front().string())),
                                 10000);
        emit exportFinished(static_cast<int>(files.size()));
    } catch (const CancelledError&) {
        statusBar()->showMessage(tr("Export cancelled: nothing written"), 10000);
    } catch (const Error& error) {
        progress.cancel();
        showError(tr("The animation could not be written; nothing was written."),
                  QString::fromStdString(error.what()));
    }
    m_viewport->update();  // the 3D view's context was not current while rendering
}

void MainWindow::showPreferences() {
    QSettings settings;
    QDialog dialog(this);
    dialog.setWindowTitle(tr("Preferences"));
    auto* autosave = new QSpinBox;
    autosave->setRange(0, 3600);
    autosave->setSuffix(tr(" s"));
    autosave->setSpecialValueText(tr("off"));
    autosave->setValue(settings.value("autosave/intervalSeconds", 60).toInt());
    auto* rate = new QSpinBox;
    rate->setRange(1, 120);
    rate->setSuffix(tr(" fps"));
    rate->setValue(m_timeline->frameRate());
    auto* ask = new QCheckBox(tr("Ask before an edit makes an interpolated frame a key frame"));
    ask->setChecked(settings.value("editing/askBeforeNewKeyFrame", false).toBool());
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    auto* form = new QFormLayout(&dialog);
    form->addRow(tr("Autosave every"), autosave);
    form->addRow(tr("Playback frame rate"), rate);
    form->addRow(ask);
    form->addRow(buttons);
    if (dialog.exec() != QDialog::Accepted) {
        return;
    }
    settings.setValue("autosave/intervalSeconds", autosave->value());
    settings.setValue("playback/framesPerSecond", rate->value());
    settings.setValue("editing/askBeforeNewKeyFrame", ask->isChecked());
    m_document->setAutosaveInterval(autosave->value());
    m_timeline->setFrameRate(rate->value());
}

void MainWindow::openUserGuide() {
    // Installed with the package, or beside the sources in a build tree.
    const QStringList candidates = {
        QCoreApplication::applicationDirPath() + "/../share/doc/rotafold/user-guide/README.md",
        QStringLiteral(ROTAFOLD_SOURCE_DIR "/docs/user-guide/README.md")};
    for (const QString& candidate : candidates) {
        if (QFileInfo::exists(candidate)) {
            const QString path = QFileInfo(candidate).absoluteFilePath();
            if (!QDesktopServices::openUrl(QUrl::fromLocalFile(path))) {
                showError(tr("No program is set up to open the user guide."),
                          tr("It is at %1 (Markdown text).").arg(path));
            }
            return;
        }
    }
    showError(tr("The user guide is not installed."),
              tr("It is in docs/user-guide/ of the Rotafold sources."));
}

void MainWindow::addRecentFile(const QString& path) {
    if (path.isEmpty()) {
        return;
    }
    QSettings settings;
    QStringList files = settings.value("recentFiles").toStringList();
    const QString absolute = QFileInfo(path).absoluteFilePath();
    files.removeAll(absolute);
    files.prepend(absolute);
    while (files.size() > kMaxRecentFiles) {
        files.removeLast();
    }
    settings.setValue("recentFiles", files);
    refreshRecentFiles();
}

void MainWindow::refreshRecentFiles() {
    m_recentMenu->clear();
    const QStringList files = QSettings().value("recentFiles").toStringList();
    int number = 1;
    for (const QString& path : files) {
        QAction* a = m_recentMenu->addAction(
            tr("&%1 %2").arg(number++).arg(QFileInfo(path).fileName()), this, [this, path] {
                if (maybeSave()) {
                    openFile(path);
                }
            });
        a->setStatusTip(path);
    }
    if (files.isEmpty()) {
        m_recentMenu->addAction(tr("(none)"))->setEnabled(false);
    } else {
        m_recentMenu->addSeparator();
        m_recentMenu->addAction(tr("&Clear"), this, [this] {
            QSettings().remove("recentFiles");
            refreshRecentFiles();
        });
    }
}

bool MainWindow::openFile(const QString& path) {
    try {
        m_document->open(path);
        return true;
    } catch (const Error& error) {
        showError(tr("Cannot open %1.").arg(path), QString::fromStdString(error.what()));
        return false;
    }
}

bool MainWindow::newFromExample(const QString& name) {
    const QString fileName = name.isEmpty() ? QString(kDefaultExample) : name;
    QFile file(":/examples/" + fileName);
    if (!file.open(QIODevice::ReadOnly)) {
        showError(tr("The bundled example is missing from this build."), file.errorString());
        return false;
    }
    try {
        const QByteArray bytes = file.readAll();
        m_document->setProject(
            parseProject(
                std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
                fileName.toStdString()),
            QString());
        return true;
    } catch (const Error& error) {
        showError(tr("The bundled example cannot be read."), QString::fromStdString(error.what()));
        return false;
    }
}

void MainWindow::refreshKeyFrames() {
    const QSignalBlocker block(m_keyFrameSelector);
    m_keyFrameSelector->clear();
    const Project& project = m_document->project();
    for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
        const KeyFrame& key = project.keyFrames[k];
        const QString name = QString::fromStdString(key.name);
        const QString frame = tr("frame %1").arg(key.frame);
        // Key frames made from a frame are named after it: no need to say it twice.
        m_keyFrameSelector->addItem(
            name == frame || name.isEmpty() ? frame : tr("%1  (%2)").arg(name, frame));
    }
    m_keyFrameSelector->setCurrentIndex(m_document->currentKeyFrame());
}

void MainWindow::updateActions() {
    const bool key = m_document->currentKeyFrame() >= 0;
    action("AddKeyFrameAction")->setEnabled(!key);
    action("RemoveKeyFrameAction")->setEnabled(key && m_document->keyFrameCount() > 1);
}

void MainWindow::showCurrentFrame() {
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    const FrameResult& result = m_document->currentFrameResult();
    const FrameEvaluation& frame = result.evaluation;
    const int keyIndex = m_document->currentKeyFrame();
    const QString frameName =
        keyIndex >= 0 ? QString::fromStdString(m_document->project().keyFrames[keyIndex].name)
                      : tr("frame %1").arg(m_document->currentFrame());
    const FrameDiagnostics diagnostics =
        render::frameDiagnostics(result, m_gapColoursAction->isChecked());
    m_viewport->showSegments(m_document->editBuilder().pattern(), frame.shape, result.pose,
                             diagnostics, displayOptions());
    const SegmentMetrics& m = frame.metrics;
    const QString collisions = frame.collisions.empty()
                                   ? tr("no collisions")
                                   : tr("%n colliding face pair(s), up to %1 mm deep", nullptr,
                                        frame.collisions.modelPairCount)
                                         .arg(frame.collisions.maxDepth, 0, 'f', 3);
    m_metrics->setText(
        tr("%1 — flatness %2 mm · angle sum %3° · isometry %4 mm · gap mean %5 mm, max %6 mm · "
           "%7 · %8")
            .arg(frameName)
            .arg(m.flatnessMax, 0, 'g', 2)
            .arg(m.angleSumErrorMax, 0, 'g', 2)
            .arg(m.isometryMax, 0, 'g', 2)
            .arg(frame.gap.mean, 0, 'f', 4)
            .arg(frame.gap.max, 0, 'f', 3)
            .arg(m.valid() ? tr("valid")
                           : tr("INVALID: %n ruling crossing(s)", nullptr, m.rulingCrossingCount()))
            .arg(collisions));
}

void MainWindow::frameWholeMotion() {
    // The camera frames every key frame, so that switching between them keeps the model in view.
    const Project& project = m_document->project();
    const SegmentBuilder& builder = m_document->editBuilder();
    const int segments = project.pattern.segmentCount;
    Eigen::AlignedBox3d bounds;
    for (int k = 0; k < m_document->keyFrameCount(); ++k) {
        const SegmentShape shape = buildKeyFrame(builder, project, k);
        for (int copy = 0; copy < segments; ++copy) {
            const Eigen::Isometry3d transform =
                segmentCopyTransform(project.keyFrames[k].pose, copy, segments);
            for (const Eigen::Vector3d& v : shape.vertices3d) {
                bounds.extend(transform * v);
            }
        }
    }
    m_viewport->setSceneBounds(bounds);
    m_viewport->resetCamera();
}

bool MainWindow::maybeSave() {
    if (!m_document->isModified()) {
        return true;
    }
    const auto answer = QMessageBox::question(
        this, tr("Unsaved changes"),
        tr("Save the changes to %1 first?").arg(m_document->displayName()),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    return answer == QMessageBox::Discard || (answer == QMessageBox::Save && saveProject(false));
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    m_timeline->pause();
    m_task->cancel();
    QSettings settings;
    settings.setValue("mainWindow/geometry", saveGeometry());
    settings.setValue("mainWindow/state", saveState(kLayoutVersion));
    settings.setValue("playback/framesPerSecond", m_timeline->frameRate());
    QMainWindow::closeEvent(event);
}

bool MainWindow::saveProject(bool askForPath) {
    QString path = m_document->filePath();
    if (askForPath || path.isEmpty()) {
        path = QFileDialog::getSaveFileName(this, tr("Save Rotafold project"), path,
                                            tr("Rotafold projects (*.rfold)"));
        if (path.isEmpty()) {
            return false;
        }
    }
    try {
        if (path == m_document->filePath()) {
            m_document->save();
        } else {
            m_document->saveAs(path);
        }
    } catch (const Error& error) {
        showError(tr("The project could not be saved."), QString::fromStdString(error.what()));
        return false;
    }
    updateTitle();
    return true;
}

void MainWindow::updateTitle() {
    // "[*]" is where Qt puts the modified marker.
    setWindowTitle(tr("%1[*] — Rotafold").arg(m_document->displayName()));
    setWindowModified(m_document->isModified());
}

void MainWindow::showError(const QString& what, const QString& detail) {
    QMessageBox box(QMessageBox::Warning, tr("Rotafold"), what, QMessageBox::Ok, this);
    box.setInformativeText(detail);
    box.exec();
}

}  // namespace rotafold::ui
