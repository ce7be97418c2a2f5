#include "rotafold/ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSignalBlocker>
#include <QStatusBar>
#include <QToolBar>

#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/model/document.h"
#include "rotafold/project_file.h"
#include "rotafold/ui/viewport_3d.h"

namespace rotafold::ui {

namespace {
const char* const kExampleResource = ":/examples/origami-sphere-6.rfold";
}  // namespace

MainWindow::MainWindow(model::Document* document, QWidget* parent)
    : QMainWindow(parent), m_document(document) {
    setObjectName("MainWindow");
    setDockNestingEnabled(true);
    resize(1200, 800);

    m_viewport = new Viewport3D;
    m_viewport->setObjectName("Viewport3D");
    m_viewportDock = new QDockWidget(tr("3D view"), this);
    m_viewportDock->setObjectName("Viewport3DDock");
    m_viewportDock->setWidget(m_viewport);
    m_viewportDock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                                QDockWidget::DockWidgetClosable);
    // The 3D view is the main pane until the other panes arrive: it spans the window.
    setCentralWidget(nullptr);
    addDockWidget(Qt::LeftDockWidgetArea, m_viewportDock);

    m_metrics = new QLabel;
    statusBar()->addPermanentWidget(m_metrics, 1);

    createActions();

    // The user's layout of the last session (QMainWindow needs objectNames on docks and bars).
    const QSettings settings;
    restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
    restoreState(settings.value("mainWindow/state").toByteArray());

    connect(m_document, &model::Document::projectReplaced, this, [this] {
        refreshKeyFrames();
        updateTitle();
        frameWholeMotion();
    });
    connect(m_document, &model::Document::currentFrameChanged, this, [this] {
        const QSignalBlocker block(m_keyFrameSelector);
        m_keyFrameSelector->setCurrentIndex(m_document->currentKeyFrame());
        showCurrentFrame();
    });
    // Every edit (and its undo) changes what the current frame shows.
    for (auto signal : {&model::Document::keyFrameAdded, &model::Document::keyFrameRemoved,
                        &model::Document::keyFrameChanged}) {
        connect(m_document, signal, this, [this] {
            refreshKeyFrames();
            showCurrentFrame();
        });
    }
    for (auto signal :
         {&model::Document::patternChanged, &model::Document::motionSettingsChanged}) {
        connect(m_document, signal, this, &MainWindow::showCurrentFrame);
    }
    connect(m_document, &model::Document::modifiedChanged, this, &MainWindow::updateTitle);
    updateTitle();
}

void MainWindow::createActions() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* example = file->addAction(tr("&New from Example"), this, [this] { newFromExample(); });
    example->setShortcut(QKeySequence::New);
    example->setStatusTip(tr("Start from the bundled origami sphere (6 segments)"));
    QAction* open = file->addAction(tr("&Open…"), this, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Open Rotafold project"), QString(),
                                         tr("Rotafold projects (*.rfold);;All files (*)"));
        if (!path.isEmpty()) {
            openFile(path);
        }
    });
    open->setShortcut(QKeySequence::Open);
    QAction* save = file->addAction(tr("&Save"), this, [this] { saveProject(false); });
    save->setShortcut(QKeySequence::Save);
    QAction* saveAs = file->addAction(tr("Save &As…"), this, [this] { saveProject(true); });
    saveAs->setShortcut(QKeySequence::SaveAs);
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), qApp, &QApplication::closeAllWindows);
    quit->setShortcut(QKeySequence::Quit);
    quit->setMenuRole(QAction::QuitRole);

    // Undo/Redo carry the command's text ("Undo Change fold angle at point 3 of key frame 81").
    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = m_document->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = m_document->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    QAction* toggle = m_viewportDock->toggleViewAction();
    toggle->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_1));
    view->addAction(toggle);
    QAction* reset = view->addAction(tr("&Reset Camera"), m_viewport, &Viewport3D::resetCamera);
    reset->setShortcut(QKeySequence(Qt::Key_Home));
    view->addSeparator();
    m_gapColoursAction = view->addAction(tr("&Gap Colours"));
    m_gapColoursAction->setObjectName("GapColoursAction");
    m_gapColoursAction->setCheckable(true);
    m_gapColoursAction->setChecked(true);
    m_gapColoursAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_G));
    m_gapColoursAction->setStatusTip(
        tr("Colour the boundary creases by the gap to the neighbouring segment (legend in mm) "
           "instead of mountain/valley"));
    connect(m_gapColoursAction, &QAction::toggled, this, [this] { showCurrentFrame(); });

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About Rotafold"), this, [this] {
        QMessageBox::about(this, tr("About Rotafold"),
                           tr("<b>Rotafold</b> %1<br>Folding motion of rotationally symmetric "
                              "curved-crease origami.<br>After Watanabe &amp; Mitani, "
                              "<i>Visualization of Folding Motion of Rotationally Symmetric "
                              "Curved Folding</i>.")
                               .arg(QApplication::applicationVersion()));
    });

    QToolBar* toolbar = addToolBar(tr("Key frames"));
    toolbar->setObjectName("KeyFrameToolBar");
    toolbar->addAction(open);
    toolbar->addSeparator();
    toolbar->addWidget(new QLabel(tr(" Key frame: ")));
    m_keyFrameSelector = new QComboBox;
    m_keyFrameSelector->setObjectName("KeyFrameSelector");
    m_keyFrameSelector->setMinimumContentsLength(14);
    m_keyFrameSelector->setToolTip(tr("The key frame shown in the 3D view"));
    toolbar->addWidget(m_keyFrameSelector);
    connect(m_keyFrameSelector, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (index >= 0) {
            try {
                m_document->setCurrentKeyFrame(index);
            } catch (const Error& error) {
                showError(tr("Cannot show this key frame."), QString::fromStdString(error.what()));
            }
        }
    });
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

bool MainWindow::newFromExample() {
    QFile file(kExampleResource);
    if (!file.open(QIODevice::ReadOnly)) {
        showError(tr("The bundled example is missing from this build."), file.errorString());
        return false;
    }
    try {
        const QByteArray bytes = file.readAll();
        m_document->setProject(
            parseProject(
                std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
                "origami-sphere-6.rfold"),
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
    FrameDiagnostics diagnostics;
    diagnostics.crossings = frame.metrics.crossings;
    diagnostics.collidingFaces = frame.collisions.collidingFaces;
    diagnostics.gapArcLength = frame.gap.arcLength;
    diagnostics.gapDistance = frame.gap.distance;
    diagnostics.showGap = m_gapColoursAction->isChecked();
    m_viewport->showSegments(m_document->editBuilder().pattern(), frame.shape, result.pose, 0,
                             diagnostics);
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

void MainWindow::closeEvent(QCloseEvent* event) {
    if (m_document->isModified()) {
        const auto answer = QMessageBox::question(
            this, tr("Unsaved changes"),
            tr("Save the changes to %1 before closing?").arg(m_document->displayName()),
            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
        if (answer == QMessageBox::Cancel || (answer == QMessageBox::Save && !saveProject(false))) {
            event->ignore();
            return;
        }
    }
    QSettings settings;
    settings.setValue("mainWindow/geometry", saveGeometry());
    settings.setValue("mainWindow/state", saveState());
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
