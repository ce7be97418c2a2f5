#include "rotafold/ui/main_window.h"

#include <algorithm>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDesktopServices>
#include <QDialog>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QStyle>
#include <QToolBar>
#include <QUndoView>
#include <QUrl>
#include <memory>
#include <string_view>

#include "rotafold/error.h"
#include "rotafold/model/document.h"
#include "rotafold/motion.h"
#include "rotafold/project_file.h"
#include "rotafold/render/animation_export.h"
#include "rotafold/ui/background_task.h"
#include "rotafold/ui/control_panel.h"
#include "rotafold/ui/crease_editor.h"
#include "rotafold/ui/export_dialog.h"
#include "rotafold/ui/metrics_chart.h"
#include "rotafold/ui/parameter_graphs.h"
#include "rotafold/ui/preferences_dialog.h"
#include "rotafold/ui/prototype_import.h"
#include "rotafold/ui/search_options_dialogs.h"
#include "rotafold/ui/timeline.h"
#include "rotafold/ui/viewport_3d.h"
#include "rotafold/ui/workbench_actions.h"
#include "rotafold/ui/workbench_tasks.h"
#include "wrapped_text.h"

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

    // The text changes at every mouse event of a drag: neither its width nor the change may
    // reach the layout, or every change re-lays out the window (StatusText). The whole text is
    // in the tool tip.
    m_metrics = new StatusText;
    m_metrics->setObjectName("StatusMetrics");
    statusBar()->addPermanentWidget(m_metrics, 1);
    m_task = new BackgroundTask(statusBar(), this);
    m_tasks = new WorkbenchTasks(*this, *m_document, *m_task);
    connect(m_tasks, &WorkbenchTasks::exportFinished, this, &MainWindow::exportFinished);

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
    for (auto signal : {&model::Document::patternChanged, &model::Document::motionSettingsChanged,
                        &model::Document::currentFrameEvaluated}) {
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

// Every action of the menus (workbench_actions.cpp) connected to what it does, and the toolbar.
void MainWindow::createActions() {
    WorkbenchActions& a = m_actions;
    a.createFileEditAndMotionMenus(*this, *m_document->undoStack());
    auto on = [this](QAction* action, auto slot) {
        connect(action, &QAction::triggered, this, slot);
    };

    // File
    on(a.newFromExample, [this] {
        if (maybeSave()) {
            newFromExample();
        }
    });
    for (QAction* example : a.examples) {
        on(example, [this, name = example->data().toString()] {
            if (maybeSave()) {
                newFromExample(name);
            }
        });
    }
    on(a.open, [this] {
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
    refreshRecentFiles();
    on(a.save, [this] { saveProject(false); });
    on(a.saveAs, [this] { saveProject(true); });
    on(a.exportFiles, [this] { exportProject(); });
    on(a.importPrototype, [this] {
        if (maybeSave()) {
            importPrototypeFiles(this, *m_document);
        }
    });
    on(a.importRulingFile, [this] { importRulingFileOfFrame(this, *m_document); });
    on(a.quit, [] { QApplication::closeAllWindows(); });

    // Edit
    on(a.preferences, [this] { showPreferences(); });

    // Motion
    on(a.addKeyFrame, [this] {
        try {
            m_document->addFrameAsKeyFrame(m_document->currentFrame());
        } catch (const Error& error) {
            showError(tr("Cannot add a key frame here."), QString::fromStdString(error.what()));
        }
    });
    on(a.removeKeyFrame, [this] {
        try {
            m_document->removeKeyFrame(m_document->currentKeyFrame());
        } catch (const Error& error) {
            showError(tr("Cannot remove this key frame."), QString::fromStdString(error.what()));
        }
    });
    on(a.optimisePose, [this] { optimisePoseOfCurrentFrame(); });
    on(a.optimiseShape, [this] {
        ShapeOptimizerOptions options = rememberedShapeOptions();
        if (askShapeOptions(this, options) && !optimiseShapeOfCurrentFrame(options)) {
            showError(tr("The shape optimisation cannot start now."),
                      tr("Another long task is running; wait for it or cancel it."));
        }
    });
    on(a.generateMotion, [this] {
        MotionGenerationOptions options = rememberedGenerationOptions();
        if (askGenerationOptions(this, m_document->project().motion.paperThickness, options) &&
            !generateMotion(options)) {
            showError(tr("The motion generation cannot start now."),
                      tr("It needs two key frames, and no other long task running."));
        }
    });
    on(a.makeItFold, [this] {
        RepairOptions options = rememberedRepairOptions();
        if (askRepairOptions(this, options) && !makeItFold(options)) {
            showError(tr("Make It Fold cannot start now."),
                      tr("It needs a folded final key frame, and no other long task running."));
        }
    });
    on(a.optimiseAllPoses, [this] { optimisePoseInAllFrames(); });
    on(a.highSampling, [this] { evaluateAtHighSampling(); });
    connect(a.poseMode, &QAction::toggled, m_viewport, &Viewport3D::setPoseDragMode);
    on(a.playPause, [this] { m_timeline->togglePlay(); });
    connect(m_timeline, &Timeline::playingChanged, a.playPause, [play = a.playPause](bool playing) {
        play->setText(playing ? tr("&Pause") : tr("&Play"));
    });
    on(a.nextFrame, [this] { m_timeline->stepFrames(1); });
    on(a.previousFrame, [this] { m_timeline->stepFrames(-1); });
    on(a.nextKeyFrame, [this] { m_timeline->jumpToKeyFrame(1); });
    on(a.previousKeyFrame, [this] { m_timeline->jumpToKeyFrame(-1); });
    on(a.firstFrame, [this] { m_timeline->jumpToEnd(-1); });
    on(a.lastFrame, [this] { m_timeline->jumpToEnd(1); });

    // The control panel shows the Motion actions as buttons: its dock comes before the View menu.
    m_controlPanel =
        new ControlPanel(m_document, {a.optimisePose, a.optimiseShape, a.generateMotion,
                                      a.optimiseAllPoses, a.highSampling, a.addKeyFrame});
    m_controlPanel->setConfirmNewKeyFrame([this](int frame) { return confirmNewKeyFrame(frame); });
    connect(m_controlPanel, &ControlPanel::statusMessage, this, &MainWindow::showStatusMessage);
    addPane(m_controlPanel, tr("Control panel"), "ControlPanelDock");

    // View and Help
    a.createViewAndHelpMenus(*this, m_docks);
    on(a.resetLayout, [this] { resetLayout(); });
    on(a.resetCamera, [this] { m_viewport->resetCamera(); });
    for (QAction* display : {a.gapColours, a.rulingsOnAll}) {
        connect(display, &QAction::toggled, this, [this] { showCurrentFrame(); });
    }
    connect(a.otherSegments, &QActionGroup::triggered, this, [this] { showCurrentFrame(); });
    on(a.userGuide, [this] { openUserGuide(); });
    on(a.about, [this] {
        QMessageBox::about(this, tr("About Rotafold"),
                           tr("<b>Rotafold</b> %1<br>Folding motion of rotationally symmetric "
                              "curved-crease origami.<br>After Watanabe &amp; Mitani, "
                              "<i>Visualization of Folding Motion of Rotationally Symmetric "
                              "Curved Folding</i>.")
                               .arg(QApplication::applicationVersion()));
    });

    QToolBar* toolbar = addToolBar(tr("Main"));
    toolbar->setObjectName("KeyFrameToolBar");
    for (QAction* action : {a.open, a.save, a.undo, a.redo}) {
        toolbar->addAction(action);
    }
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
    for (QAction* action : {a.playPause, a.poseMode, a.optimisePose, a.addKeyFrame}) {
        toolbar->addAction(action);
    }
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
    return m_tasks->optimisePoseInAllFrames();
}

bool MainWindow::optimiseShapeOfCurrentFrame(const ShapeOptimizerOptions& options) {
    return m_tasks->optimiseShapeOfCurrentFrame(options);
}

bool MainWindow::generateMotion(const MotionGenerationOptions& options) {
    return m_tasks->generateMotion(options);
}

bool MainWindow::makeItFold(const RepairOptions& options) {
    return m_tasks->makeItFold(options);
}

bool MainWindow::evaluateAtHighSampling() {
    return m_tasks->evaluateAtHighSampling();
}

bool MainWindow::startExport(const ExportRequest& request, QString* why) {
    return m_tasks->startExport(request, why);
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
    display.rulingsOnAll = m_actions.rulingsOnAll->isChecked();
    const int mode = static_cast<int>(
        m_actions.otherSegments->actions().indexOf(m_actions.otherSegments->checkedAction()));
    display.others = static_cast<DisplayOptions::OtherSegments>(std::max(0, mode));
    return display;
}

void MainWindow::showPreferences() {
    Preferences preferences = Preferences::remembered();
    preferences.framesPerSecond = m_timeline->frameRate();
    if (!askPreferences(this, preferences)) {
        return;
    }
    preferences.remember();
    m_document->setAutosaveInterval(preferences.autosaveSeconds);
    m_timeline->setFrameRate(preferences.framesPerSecond);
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
    m_actions.recentMenu->clear();
    const QStringList files = QSettings().value("recentFiles").toStringList();
    int number = 1;
    for (const QString& path : files) {
        QAction* a = m_actions.recentMenu->addAction(
            tr("&%1 %2").arg(number++).arg(QFileInfo(path).fileName()), this, [this, path] {
                if (maybeSave()) {
                    openFile(path);
                }
            });
        a->setStatusTip(path);
    }
    if (files.isEmpty()) {
        m_actions.recentMenu->addAction(tr("(none)"))->setEnabled(false);
    } else {
        m_actions.recentMenu->addSeparator();
        m_actions.recentMenu->addAction(tr("&Clear"), this, [this] {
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
    QStringList items;
    const Project& project = m_document->project();
    for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
        const KeyFrame& key = project.keyFrames[k];
        const QString name = QString::fromStdString(key.name);
        const QString frame = tr("frame %1").arg(key.frame);
        // Key frames made from a frame are named after it: no need to say it twice.
        items.append(name == frame || name.isEmpty() ? frame : tr("%1  (%2)").arg(name, frame));
    }
    const QSignalBlocker block(m_keyFrameSelector);
    // Rebuilt only when a name or a frame changed: not at every step of a drag.
    bool same = m_keyFrameSelector->count() == items.size();
    for (int k = 0; same && k < items.size(); ++k) {
        same = m_keyFrameSelector->itemText(k) == items[k];
    }
    if (!same) {
        m_keyFrameSelector->clear();
        m_keyFrameSelector->addItems(items);
    }
    if (m_keyFrameSelector->currentIndex() != m_document->currentKeyFrame()) {
        m_keyFrameSelector->setCurrentIndex(m_document->currentKeyFrame());
    }
}

void MainWindow::updateActions() {
    const bool key = m_document->currentKeyFrame() >= 0;
    m_actions.addKeyFrame->setEnabled(!key);
    m_actions.removeKeyFrame->setEnabled(key && m_document->keyFrameCount() > 1);
}

void MainWindow::showCurrentFrame() {
    if (m_document->keyFrameCount() == 0) {
        return;
    }
    // During a drag the frame of the latest edit comes from a worker (currentFrameEvaluated):
    // until then the view keeps the last completed one it shows.
    const FrameResult* ready = m_document->currentFrameResultIfReady();
    if (!ready) {
        return;
    }
    const FrameResult& result = *ready;
    const FrameEvaluation& frame = result.evaluation;
    const int keyIndex = m_document->currentKeyFrame();
    const QString frameName =
        keyIndex >= 0 ? QString::fromStdString(m_document->project().keyFrames[keyIndex].name)
                      : tr("frame %1").arg(m_document->currentFrame());
    const FrameDiagnostics diagnostics =
        render::frameDiagnostics(result, m_actions.gapColours->isChecked());
    m_viewport->showSegments(m_document->editBuilder().pattern(), frame.shape, result.pose,
                             diagnostics, displayOptions());
    const SegmentMetrics& m = frame.metrics;
    const QString collisions = frame.collisions.empty()
                                   ? tr("no collisions")
                                   : tr("%n colliding face pair(s), up to %1 mm deep", nullptr,
                                        frame.collisions.modelPairCount)
                                         .arg(frame.collisions.maxDepth, 0, 'f', 3);
    // Which sampling these numbers are at: the export's (the default), or a coarser one the
    // user chose for speed, whose numbers the exports will not show.
    const Project& project = m_document->project();
    const int editing = project.editSampling.creaseSamples;
    const int exported = project.exportSampling.creaseSamples;
    const QString sampling = editing == exported
                                 ? tr("n = %1, as exported").arg(editing)
                                 : tr("n = %1 (exports at n = %2)").arg(editing).arg(exported);
    const QString text =
        tr("%1 — flatness %2 mm · angle sum %3° · isometry %4 mm · gap mean %5 mm, max %6 mm · "
           "%7 · %8 · %9")
            .arg(frameName)
            .arg(m.flatnessMax, 0, 'g', 2)
            .arg(m.angleSumErrorMax, 0, 'g', 2)
            .arg(m.isometryMax, 0, 'g', 2)
            .arg(frame.gap.mean, 0, 'f', 4)
            .arg(frame.gap.max, 0, 'f', 3)
            .arg(m.valid() ? tr("valid")
                           : tr("INVALID: %n ruling crossing(s)", nullptr, m.rulingCrossingCount()))
            .arg(collisions)
            .arg(sampling);
    m_metrics->setText(text);
    m_metrics->setToolTip(text);  // the line may be wider than the window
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
