// The workbench under Xvfb, driven by simulated mouse and keyboard input: scrubbing, dragging
// graph points, crease control points and the segment pose, key frames, playback, the metrics
// chart, background tasks, saving, and the dock layout across sessions.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QImageReader>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoView>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <utility>

#include "rotafold/fold_format.h"
#include "rotafold/model/document.h"
#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"
#include "rotafold/shape_optimizer.h"
#include "rotafold/ui/background_task.h"
#include "rotafold/ui/control_panel.h"
#include "rotafold/ui/crease_editor.h"
#include "rotafold/ui/export_dialog.h"
#include "rotafold/ui/main_window.h"
#include "rotafold/ui/metrics_chart.h"
#include "rotafold/ui/parameter_graphs.h"
#include "rotafold/ui/search_options_dialogs.h"
#include "rotafold/ui/timeline.h"
#include "rotafold/ui/viewport_3d.h"
#include "rotafold/ui/workbench_actions.h"
#include "ui/workbench_fixture.h"
#include "wrapped_text.h"

namespace rotafold::ui {
namespace {

using Profile = ParameterGraphs::Profile;

TEST_F(WorkbenchTest, EveryPaneIsADockWithAViewMenuToggle) {
    const QStringList expected = {"Viewport3DDock",  "CreaseEditorDock", "ParameterGraphsDock",
                                  "TimelineDock",    "MetricsDock",      "UndoHistoryDock",
                                  "ControlPanelDock"};
    QStringList names;
    for (QDockWidget* dock : window->docks()) {
        names << dock->objectName();
        EXPECT_TRUE(dock->features() & QDockWidget::DockWidgetFloatable);
        EXPECT_TRUE(dock->features() & QDockWidget::DockWidgetClosable);
        EXPECT_EQ(dock->toggleViewAction()->objectName(), dock->objectName() + "Toggle");
        EXPECT_FALSE(dock->toggleViewAction()->shortcut().isEmpty());
    }
    EXPECT_EQ(names, expected);
    // Every named action exists and sits in a menu (or the toolbar).
    const WorkbenchActions& a = window->actions();
    for (QAction* action : {a.newFromExample,
                            a.open,
                            a.save,
                            a.saveAs,
                            a.exportFiles,
                            a.quit,
                            a.undo,
                            a.redo,
                            a.preferences,
                            a.resetCamera,
                            a.addKeyFrame,
                            a.removeKeyFrame,
                            a.optimisePose,
                            a.optimiseShape,
                            a.generateMotion,
                            a.optimiseAllPoses,
                            a.highSampling,
                            a.poseMode,
                            a.playPause,
                            a.nextFrame,
                            a.previousFrame,
                            a.nextKeyFrame,
                            a.previousKeyFrame,
                            a.firstFrame,
                            a.lastFrame,
                            a.resetLayout,
                            a.gapColours,
                            a.rulingsOnAll,
                            a.othersSolid,
                            a.othersWireframe,
                            a.othersHidden,
                            a.userGuide,
                            a.about}) {
        ASSERT_NE(action, nullptr);
        EXPECT_FALSE(action->associatedObjects().isEmpty()) << action->objectName().toStdString();
    }
    EXPECT_EQ(window->actions().undo->shortcut(), QKeySequence(QKeySequence::Undo));
    EXPECT_EQ(window->actions().save->shortcut(), QKeySequence(QKeySequence::Save));
    EXPECT_EQ(window->actions().playPause->shortcut(), QKeySequence(Qt::Key_Space));
}

// The status line says at which sampling its numbers are: the export's, or a coarser one
// chosen for speed (the hand-made sphere edits at n = 41), and follows a change and its undo.
TEST_F(WorkbenchTest, TheStatusLineNamesTheSamplingOfItsNumbers) {
    auto* status = window->findChild<StatusText*>("StatusMetrics");
    ASSERT_NE(status, nullptr);
    EXPECT_TRUE(status->text().contains("n = 41 (exports at n = 161)"))
        << status->text().toStdString();
    document.setEditCreaseSamples(161);
    EXPECT_TRUE(status->text().contains("n = 161, as exported")) << status->text().toStdString();
    EXPECT_TRUE(status->text().contains("flatness"));
    document.undoStack()->undo();
    EXPECT_TRUE(status->text().contains("n = 41 (exports at n = 161)"));
    EXPECT_EQ(status->toolTip(), status->text());
}

TEST_F(WorkbenchTest, ScrubbingTheTimelineShowsThatFrame) {
    TimelineTrack* track = window->timeline()->track();
    const auto before = shownVertices();
    const QPoint at(static_cast<int>(std::lround(track->frameX(64))), track->height() / 2);
    QTest::mousePress(track, Qt::LeftButton, Qt::NoModifier, at);
    QTest::mouseMove(track,
                     at + QPoint(static_cast<int>(track->frameX(66) - track->frameX(64)), 0));
    QTest::mouseRelease(track, Qt::LeftButton, Qt::NoModifier,
                        at + QPoint(static_cast<int>(track->frameX(66) - track->frameX(64)), 0));
    EXPECT_EQ(document.currentFrame(), 66);
    EXPECT_EQ(document.currentKeyFrame(), -1);  // interpolated between 60 and 70
    EXPECT_GT(largestMove(before, shownVertices()), 1.0) << "the 3D view did not follow";
    // The shown segment is the interpolated frame with its re-optimised pose.
    const FrameResult& result = document.currentFrameResult();
    EXPECT_TRUE(result.poseOptimization.has_value());
    const Eigen::Vector3d expected =
        segmentCopyTransform(result.pose, 0, 6) * result.evaluation.shape.vertices3d[5];
    EXPECT_LT((window->viewport()->shownVertex(0, 5) - expected).norm(), 1e-9);
    // Keyboard steps and jumps.
    window->actions().nextFrame->trigger();
    EXPECT_EQ(document.currentFrame(), 67);
    window->actions().nextKeyFrame->trigger();
    EXPECT_EQ(document.currentFrame(), 70);
    window->actions().previousKeyFrame->trigger();
    EXPECT_EQ(document.currentFrame(), 60);
    window->actions().firstFrame->trigger();
    EXPECT_EQ(document.currentFrame(), 0);
}

// Counts the paint events of some widgets.
class PaintCounter : public QObject {
public:
    explicit PaintCounter(std::vector<QWidget*> widgets) : m_widgets(std::move(widgets)) {
        m_counts.assign(m_widgets.size(), 0);
        for (QWidget* widget : m_widgets) {
            widget->installEventFilter(this);
        }
    }
    int count(std::size_t widget) const { return m_counts[widget]; }

protected:
    bool eventFilter(QObject* watched, QEvent* event) override {
        if (event->type() == QEvent::Paint) {
            for (std::size_t k = 0; k < m_widgets.size(); ++k) {
                m_counts[k] += watched == m_widgets[k] ? 1 : 0;
            }
        }
        return false;
    }

private:
    std::vector<QWidget*> m_widgets;
    std::vector<int> m_counts;
};

TEST_F(WorkbenchTest, ShowingAnotherFramePaintsEachPaneOnce) {
    // A frame's change reaches each pane through several signals (the frame, its evaluation):
    // they must end in one paint of each, not one per signal (a graphics view's scene would
    // paint the window at once when it has processed its changes).
    ParameterGraphs* graphs = window->parameterGraphs();
    PaintCounter paints(
        {window->viewport(), graphs->plot(Profile::FoldAngle), graphs->plot(Profile::Torsion)});
    for (const int frame : {64, 65, 66}) {
        const std::vector<int> before{paints.count(0), paints.count(1), paints.count(2)};
        document.setCurrentFrame(frame);
        // The posted events, pass by pass as the event loop delivers them, but not the window
        // system's: another window on the display taking the focus would repaint everything.
        for (int pass = 0; pass < 4; ++pass) {
            QCoreApplication::sendPostedEvents();
        }
        EXPECT_EQ(paints.count(0) - before[0], 1) << "3D view, frame " << frame;
        EXPECT_EQ(paints.count(1) - before[1], 1) << "fold-angle chart, frame " << frame;
        EXPECT_EQ(paints.count(2) - before[2], 1) << "torsion chart, frame " << frame;
    }
}

// Counts the layout requests some widgets receive.
class LayoutCounter : public QObject {
public:
    explicit LayoutCounter(const std::vector<QWidget*>& widgets) {
        for (QWidget* widget : widgets) {
            widget->installEventFilter(this);
        }
    }
    int count = 0;

protected:
    bool eventFilter(QObject*, QEvent* event) override {
        count += event->type() == QEvent::LayoutRequest ? 1 : 0;
        return false;
    }
};

TEST_F(WorkbenchTest, ACreaseDragsEventsRelayOutNoPane) {
    // The status texts change at every event (the metrics line, the crease editor's message):
    // as labels they laid out the status bar, the crease editor's pane and the main window again.
    CreaseCanvas* canvas = window->creaseEditor()->canvas();
    const QPoint point = canvas->controlPointPosition(0).toPoint();
    QTest::mousePress(canvas, Qt::LeftButton, Qt::NoModifier, point);
    QTest::mouseMove(canvas, point + QPoint(0, -2));
    // The first event's frame and what it relays out (the first message, the panes' first
    // refresh in the drag) belong to the warm-up: under ASAN the worker's frame of the first
    // move may not be in after a fixed wait.
    document.waitForCurrentFrame();
    QTest::qWait(50);
    auto* metrics = window->findChild<StatusText*>("StatusMetrics");
    ASSERT_NE(metrics, nullptr);
    LayoutCounter layouts({window.get(), window->statusBar(), window->creaseEditor(),
                           window->creaseEditor()->parentWidget()});
    // The events of the drag and the views' refresh, without the event loop in between: what
    // else the window system delivers meanwhile (another window on the display taking the
    // focus) may lay out the window too, and is not this test's business. The warm-up's
    // layout requests first: each level's relayout posts its parent's (the message's label, the
    // pane, its dock, the window), one level per pass. Then the layout requests the drag
    // posted, if any.
    for (int level = 0; level < 8; ++level) {
        QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    }
    layouts.count = 0;
    const QString before = metrics->text();
    for (int k = 1; k <= 4; ++k) {
        QTest::mouseMove(canvas, point + QPoint(0, -2 - k));
        document.waitForCurrentFrame();
    }
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    EXPECT_NE(metrics->text(), before) << "the metrics line follows the drag";
    EXPECT_EQ(layouts.count, 0);
    QTest::mouseRelease(canvas, Qt::LeftButton, Qt::NoModifier, point + QPoint(0, -6));
}

TEST_F(WorkbenchTest, DraggingAGraphPointEditsTheKeyFrameAndUndoRestoresItExactly) {
    document.setCurrentFrame(81);
    QTest::qWait(20);
    ASSERT_GE(document.currentKeyFrame(), 0);
    const Project original = document.project();
    const auto before = shownVertices();
    const QImage beforeImage = window->viewport()->grabFramebuffer();
    const int commands = document.undoStack()->count();
    QWidget* chart = window->parameterGraphs()->plot(Profile::FoldAngle);
    const QPoint point =
        window->parameterGraphs()->controlPointPosition(Profile::FoldAngle, 2).toPoint();
    drag(chart, point, QPoint(0, -25));
    const int key = keyIndexAt(81);
    const double changed = document.project().keyFrames[key].fold.foldAngle[2];
    EXPECT_GT(changed, original.keyFrames[key].fold.foldAngle[2] + 1e-3) << "dragged up: larger";
    EXPECT_EQ(document.undoStack()->count(), commands + 1) << "the drag is one undo step";
    EXPECT_GT(largestMove(before, shownVertices()), 0.1) << "the 3D mesh did not change";
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), original);
    EXPECT_EQ(largestMove(before, shownVertices()), 0.0);
    const QImage afterUndo = window->viewport()->grabFramebuffer();
    EXPECT_EQ(beforeImage, afterUndo) << "undo restores the rendered pixels";
}

TEST_F(WorkbenchTest, EditingAnInterpolatedFrameMakesItAKeyFrameInTheSameUndoStep) {
    document.setCurrentFrame(64);
    QTest::qWait(20);
    const Project original = document.project();
    const int commands = document.undoStack()->count();
    QWidget* chart = window->parameterGraphs()->plot(Profile::Torsion);
    const QPoint point =
        window->parameterGraphs()->controlPointPosition(Profile::Torsion, 1).toPoint();
    drag(chart, point, QPoint(0, 15));
    ASSERT_EQ(document.keyFrameCount(), static_cast<int>(original.keyFrames.size()) + 1);
    EXPECT_EQ(document.currentKeyFrame(), keyIndexAt(64));
    EXPECT_EQ(document.undoStack()->count(), commands + 1);
    EXPECT_NE(document.project().keyFrames[keyIndexAt(64)].fold.torsion[1],
              document.currentFrameResult().state.fold.torsion[1] + 1.0);
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), original);
    EXPECT_EQ(document.currentKeyFrame(), -1);
}

TEST_F(WorkbenchTest, APoseDragMovesAllSegmentsSymmetricallyAsOneUndoStep) {
    document.setCurrentFrame(60);  // the dome key frame
    QTest::qWait(20);
    const int key = document.currentKeyFrame();
    ASSERT_GE(key, 0);
    const SegmentPose original = document.project().keyFrames[key].pose;
    const auto before = shownVertices();
    const int commands = document.undoStack()->count();
    Viewport3D* view = window->viewport();
    const QPoint centre = view->rect().center();
    // Ctrl + left drag rotates the segment; Ctrl + right drag translates it.
    drag(view, centre, QPoint(30, 12), 10, Qt::LeftButton, Qt::ControlModifier);
    drag(view, centre, QPoint(-20, 0), 5, Qt::RightButton, Qt::ControlModifier);
    EXPECT_EQ(document.undoStack()->count(), commands + 2) << "one undo step per drag";
    const SegmentPose moved = document.project().keyFrames[key].pose;
    EXPECT_GT(moved.rotation.angularDistance(original.rotation), 0.05);
    EXPECT_GT((moved.translation - original.translation).norm(), 0.5);
    EXPECT_GT(largestMove(before, shownVertices()), 1.0);
    // Every copy is the first rotated by 2πk/N about the axis: the clones followed.
    const int n = document.project().pattern.segmentCount;
    ASSERT_EQ(view->shownCopyCount(), n);
    const int vertices = static_cast<int>(document.currentEvaluation().shape.vertices3d.size());
    for (int copy = 1; copy < n; ++copy) {
        const Eigen::Matrix3d turn = rotationAboutZ(2.0 * std::numbers::pi * copy / n);
        for (int v = 0; v < vertices; v += 17) {
            EXPECT_LT((view->shownVertex(copy, v) - turn * view->shownVertex(0, v)).norm(), 1e-9);
        }
    }
    window->actions().undo->trigger();
    window->actions().undo->trigger();
    EXPECT_EQ(document.project().keyFrames[key].pose, original);
    EXPECT_EQ(largestMove(before, shownVertices()), 0.0);
}

TEST_F(WorkbenchTest, AddingAKeyFrameReinterpolatesItsNeighbours) {
    document.setCurrentFrame(64);
    auto foldAt = [this](int frame) { return document.motionFrames()[frame].state.fold; };
    const FoldParameters at62 = foldAt(62), at66 = foldAt(66), at50 = foldAt(50), at80 = foldAt(80);
    window->actions().addKeyFrame->trigger();
    const int key = keyIndexAt(64);
    ASSERT_GE(key, 0);
    // Made from the frame as shown: it pins the pose only (a square on the timeline) …
    window->timeline()->track()->refreshKeyFrames();
    EXPECT_TRUE(window->timeline()->track()->poseOnly()[key]);
    // … until its shape is edited.
    document.setFoldAngle(key, 2, document.project().keyFrames[key].fold.foldAngle[2] + 0.05);
    EXPECT_FALSE(window->timeline()->track()->poseOnly()[key]);
    ASSERT_TRUE(document.waitForMotionEvaluation());
    EXPECT_NE(foldAt(62), at62);
    EXPECT_NE(foldAt(66), at66);
    EXPECT_EQ(foldAt(50), at50) << "before the previous key frame nothing changes";
    EXPECT_EQ(foldAt(80), at80) << "after the next key frame nothing changes";
    EXPECT_EQ(window->metricsChart()->plottedFrameCount(), document.frameCount());
}

TEST_F(WorkbenchTest, DraggingACreaseControlPointBendsTheCreaseAndUndoes) {
    CreaseCanvas* canvas = window->creaseEditor()->canvas();
    ASSERT_GE(canvas->controlPointCount(), 1);
    const Project original = document.project();
    const QPoint point = canvas->controlPointPosition(0).toPoint();
    drag(canvas, point, QPoint(0, -6));
    EXPECT_NE(document.project().pattern.creaseCurvature, original.pattern.creaseCurvature);
    EXPECT_EQ(document.undoStack()->count(), 1);
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), original);
}

TEST_F(WorkbenchTest, TheCreaseEditorsControlsRebuildEveryPane) {
    const auto before = shownVertices();
    CreaseCanvas* canvas = window->creaseEditor()->canvas();
    // A bend of the crease shows in the 3D view while dragging (here: after the last move).
    QTest::mousePress(canvas, Qt::LeftButton, Qt::NoModifier,
                      canvas->controlPointPosition(0).toPoint());
    QTest::mouseMove(canvas, canvas->controlPointPosition(0).toPoint() + QPoint(0, -5));
    EXPECT_GT(largestMove(before, shownVertices()), 0.01) << "no live 3D update";
    QTest::mouseRelease(canvas, Qt::LeftButton, Qt::NoModifier,
                        canvas->controlPointPosition(0).toPoint());
    window->actions().undo->trigger();
    // N from the spin box: the 3D view shows that many copies, the sheet that many segments.
    window->creaseEditor()->segmentCount()->setValue(8);
    EXPECT_EQ(document.project().pattern.segmentCount, 8);
    EXPECT_EQ(window->viewport()->shownCopyCount(), 8);
    window->actions().undo->trigger();
    EXPECT_EQ(window->viewport()->shownCopyCount(), 6);
    EXPECT_EQ(window->creaseEditor()->segmentCount()->value(), 6) << "the spin box follows undo";
}

TEST_F(WorkbenchTest, EditingTheControlPanelsTableAndPoseIsUndoable) {
    document.setCurrentFrame(81);
    QTest::qWait(20);
    const Project original = document.project();
    const int key = document.currentKeyFrame();
    QTableWidget* table = window->controlPanel()->profileTable();
    ASSERT_EQ(table->rowCount(), 5);
    table->item(2, 0)->setText("95.5");
    EXPECT_NEAR(document.project().keyFrames[key].fold.foldAngle[2], 95.5 * std::numbers::pi / 180,
                1e-12);
    table->item(3, 1)->setText("0.004");
    EXPECT_EQ(document.project().keyFrames[key].fold.torsion[3], 0.004);
    table->item(3, 1)->setText("not a number");
    EXPECT_EQ(document.project().keyFrames[key].fold.torsion[3], 0.004) << "refused, unchanged";
    window->controlPanel()->poseField(3)->setValue(5.0);  // the shift x′ of §5.3
    EXPECT_NEAR(reducedFromPose(document.project().keyFrames[key].pose).tx, 5.0, 1e-9);
    EXPECT_EQ(document.undoStack()->count(), 3);
    for (int k = 0; k < 3; ++k) {
        window->actions().undo->trigger();
    }
    EXPECT_EQ(document.project(), original);
    // At an interpolated frame the edit makes the frame a key frame, in the same step.
    document.setCurrentFrame(64);
    QTest::qWait(20);
    window->controlPanel()->profileTable()->item(0, 0)->setText("90");
    EXPECT_GE(document.currentKeyFrame(), 0);
    EXPECT_EQ(document.undoStack()->count(), 1);
}

TEST_F(WorkbenchTest, WithTheAskPreferenceDecliningLeavesTheFrameInterpolated) {
    QSettings().setValue("editing/askBeforeNewKeyFrame", true);
    document.setCurrentFrame(64);
    QTest::qWait(20);
    const Project original = document.project();
    int asked = 0;
    // Answer the question when it appears: first No, then Yes.
    auto answer = [&](QMessageBox::StandardButton button) {
        QTimer::singleShot(50, [&asked, button] {
            if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
                ++asked;
                box->button(button)->click();
            }
        });
    };
    QWidget* chart = window->parameterGraphs()->plot(Profile::FoldAngle);
    const QPoint point =
        window->parameterGraphs()->controlPointPosition(Profile::FoldAngle, 0).toPoint();
    answer(QMessageBox::No);
    drag(chart, point, QPoint(0, -15));
    EXPECT_EQ(asked, 1);
    EXPECT_EQ(document.project(), original);
    answer(QMessageBox::Yes);
    drag(chart, point, QPoint(0, -15));
    EXPECT_EQ(asked, 2);
    EXPECT_EQ(document.keyFrameCount(), static_cast<int>(original.keyFrames.size()) + 1);
    QSettings().remove("editing/askBeforeNewKeyFrame");
}

// Unsaved changes are never dropped without asking: closing, New from Example and opening ask
// Save / Discard / Cancel.
TEST_F(WorkbenchTest, UnsavedChangesAreKeptUnlessTheUserDiscardsThem) {
    document.setCurrentFrame(81);
    document.setTorsion(document.currentKeyFrame(), 0, 0.002);
    const Project edited = document.project();
    auto answer = [](QMessageBox::StandardButton button) {
        QTimer::singleShot(50, [button] {
            if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
                box->button(button)->click();
            }
        });
    };
    answer(QMessageBox::Cancel);
    EXPECT_FALSE(window->close());
    EXPECT_TRUE(window->isVisible());
    answer(QMessageBox::Cancel);
    window->actions().newFromExample->trigger();
    EXPECT_EQ(document.project(), edited);
    EXPECT_TRUE(document.isModified());
    answer(QMessageBox::Discard);
    window->actions().newFromExample->trigger();
    EXPECT_FALSE(document.isModified());
    // The bundled example (a resource of the ui library) replaced the edited project.
    EXPECT_EQ(document.project(), readProjectFile(ROTAFOLD_EXAMPLE_FILE));
    EXPECT_TRUE(document.filePath().isEmpty());
}

TEST_F(WorkbenchTest, ClickingTheMetricsChartJumpsToThatFrame) {
    MetricsChart* chart = window->metricsChart();
    const QPoint at = chart->framePosition(30).toPoint();
    QTest::mouseClick(chart->chartView()->viewport(), Qt::LeftButton, Qt::NoModifier, at);
    EXPECT_NEAR(document.currentFrame(), 30, 1);
}

TEST_F(WorkbenchTest, TheMetricsChartShowsTheMaterialGapBesideThePapersGap) {
    MetricsChart* chart = window->metricsChart();
    auto* toggle = chart->findChild<QCheckBox*>("ShowMaterialGap");
    ASSERT_NE(toggle, nullptr);
    toggle->setChecked(false);
    EXPECT_EQ(chart->materialGapFrameCount(), 0);
    toggle->click();
    EXPECT_TRUE(chart->materialGapShown());
    EXPECT_EQ(chart->materialGapFrameCount(), document.frameCount());
    toggle->click();
    EXPECT_EQ(chart->materialGapFrameCount(), 0);
}

TEST_F(WorkbenchTest, ThePaperThicknessFieldIsAnUndoableEdit) {
    QDoubleSpinBox* field = window->controlPanel()->paperThickness();
    ASSERT_NE(field, nullptr);
    EXPECT_DOUBLE_EQ(field->value(), document.project().motion.paperThickness);
    const Project before = document.project();
    field->setValue(0.3);
    EXPECT_DOUBLE_EQ(document.project().motion.paperThickness, 0.3);
    EXPECT_EQ(document.undoStack()->count(), 1);
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), before);
    EXPECT_DOUBLE_EQ(field->value(), before.motion.paperThickness);
}

TEST_F(WorkbenchTest, PlaybackAdvancesAndPauses) {
    document.setCurrentFrame(0);
    window->timeline()->setFrameRate(50);
    window->actions().playPause->trigger();
    EXPECT_TRUE(window->timeline()->isPlaying());
    // Three frames however slowly this machine renders them (software GL, sanitizers, a loaded
    // CI runner): a fixed wait made this test depend on the machine's speed.
    EXPECT_TRUE(QTest::qWaitFor([&] { return document.currentFrame() >= 3; }, 20000));
    window->actions().playPause->trigger();
    EXPECT_FALSE(window->timeline()->isPlaying());
    const int reached = document.currentFrame();
    EXPECT_GE(reached, 3);
    QTest::qWait(100);
    EXPECT_EQ(document.currentFrame(), reached);
}

TEST_F(WorkbenchTest, OptimisePoseInAllFramesRunsInTheBackgroundAsOneUndoStep) {
    // Disturb two key poses so that there is something to optimise.
    for (int frame : {60, 81}) {
        const int key = keyIndexAt(frame);
        SegmentPose pose = document.project().keyFrames[key].pose;
        pose.translation.x() += 1.5;
        document.setPose(key, pose);
    }
    const Project disturbed = document.project();
    const int commands = document.undoStack()->count();
    ASSERT_TRUE(window->optimisePoseInAllFrames());
    EXPECT_TRUE(window->backgroundTask()->running());
    EXPECT_FALSE(window->optimisePoseInAllFrames()) << "one long task at a time";
    ASSERT_TRUE(window->backgroundTask()->wait());
    EXPECT_EQ(document.undoStack()->count(), commands + 1);
    EXPECT_NE(document.project(), disturbed);
    ASSERT_TRUE(document.waitForMotionEvaluation());
    EXPECT_LT(document.motionFrames()[60].evaluation.gap.mean, 0.6)
        << "the dome key frame's gap is closed again";
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), disturbed);
}

TEST_F(WorkbenchTest, CancellingAHighSamplingEvaluationKeepsTheProject) {
    const Project original = document.project();
    ASSERT_TRUE(window->evaluateAtHighSampling());
    window->backgroundTask()->cancelButton()->click();
    ASSERT_TRUE(window->backgroundTask()->wait());
    EXPECT_EQ(document.project(), original);
    EXPECT_EQ(document.undoStack()->count(), 0);
}

TEST_F(WorkbenchTest, SavingAndReopeningGivesTheSameProject) {
    document.setCurrentFrame(81);
    const int key = document.currentKeyFrame();
    document.setTorsion(key, 0, 0.001);
    QTemporaryDir folder;
    const QString path = folder.filePath("edited.rfold");
    document.saveAs(path);
    EXPECT_FALSE(document.isModified());
    EXPECT_FALSE(window->isWindowModified());
    model::Document reopened;
    reopened.open(path);
    EXPECT_EQ(reopened.project(), document.project());
    EXPECT_TRUE(window->windowTitle().startsWith("edited.rfold"));
}

ExportRequest exportRequest(ExportRequest::Kind kind, const QString& path,
                            ExportRequest::Frames frames = ExportRequest::Frames::KeyFrames) {
    ExportRequest request;
    request.kind = kind;
    request.path = path;
    request.frames = frames;
    return request;
}

TEST_F(WorkbenchTest, ExportingTheAnimationRunsInTheBackgroundAndWritesEveryFrame) {
    QTemporaryDir folder;
    const QString path = folder.filePath("motion.fold");
    std::vector<std::pair<int, int>> progress;
    QObject::connect(window->backgroundTask(), &BackgroundTask::progressChanged, window.get(),
                     [&](int done, int total) { progress.emplace_back(done, total); });
    // A coarse sheet (its layout is tested elsewhere): the test is about the frames.
    ExportRequest request =
        exportRequest(ExportRequest::Kind::Fold, path, ExportRequest::Frames::All);
    request.edgeLengthMm = 20.0;
    request.isometryToleranceMm = 0.5;
    ASSERT_TRUE(window->startExport(request));
    EXPECT_TRUE(window->backgroundTask()->running());
    ASSERT_TRUE(window->backgroundTask()->wait(120000));
    // The progress bar was told, last of all that every frame is done.
    ASSERT_FALSE(progress.empty());
    EXPECT_EQ(progress.back(), std::make_pair(document.frameCount(), document.frameCount()));
    QFile file(path);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly));
    const std::string text = file.readAll().toStdString();
    EXPECT_TRUE(foldSpecViolations(text).empty());
    const auto fold = nlohmann::json::parse(text);
    EXPECT_EQ(fold["file_frames"].size(), static_cast<std::size_t>(document.frameCount()));
    // A mesh of the current frame, interpolated or not.
    document.setCurrentFrame(64);
    ASSERT_TRUE(window->startExport(exportRequest(
        ExportRequest::Kind::Mesh, folder.filePath("frame.obj"), ExportRequest::Frames::Current)));
    ASSERT_TRUE(window->backgroundTask()->wait());
    EXPECT_GT(QFileInfo(folder.filePath("frame.obj")).size(), 10000);
}

// Cancel while the frames are evaluated: the export stops and writes nothing. Cancelled at once
// (not on a progress report, which the GUI thread may see only after the worker finished).
TEST_F(WorkbenchTest, CancellingAnExportWritesNothing) {
    QTemporaryDir folder;
    QSignalSpy finished(window.get(), &MainWindow::exportFinished);
    const QString cancelled = folder.filePath("cancelled.fold");
    ASSERT_TRUE(window->startExport(
        exportRequest(ExportRequest::Kind::Fold, cancelled, ExportRequest::Frames::All)));
    window->backgroundTask()->cancelButton()->click();
    ASSERT_TRUE(window->backgroundTask()->wait(120000));
    EXPECT_FALSE(QFileInfo::exists(cancelled));
    EXPECT_TRUE(finished.isEmpty());
    EXPECT_EQ(window->statusBar()->currentMessage(), "Export cancelled: nothing written");
}

// Every kind of File ▸ Export… writes its files from the workbench, read back here.
TEST_F(WorkbenchTest, EveryExportKindWritesItsFiles) {
    QTemporaryDir folder;
    QSignalSpy finished(window.get(), &MainWindow::exportFinished);
    auto run = [&](const ExportRequest& request) {
        QString why;
        EXPECT_TRUE(window->startExport(request, &why)) << why.toStdString();
        EXPECT_TRUE(window->backgroundTask()->wait(120000));
        return finished.isEmpty() ? 0 : finished.takeLast().at(0).toInt();
    };
    document.setCurrentFrame(119);
    // One sheet: the key frames as one glTF animation, and the status bar says how it holds them.
    EXPECT_EQ(run(exportRequest(ExportRequest::Kind::Mesh, folder.filePath("keys.glb"))), 1);
    EXPECT_TRUE(QFileInfo::exists(folder.filePath("keys.glb")));
    EXPECT_TRUE(window->statusBar()->currentMessage().contains("one sheet of"))
        << window->statusBar()->currentMessage().toStdString();
    // The pieces: a numbered file per frame.
    ExportRequest pieces = exportRequest(ExportRequest::Kind::Mesh, folder.filePath("keys.obj"));
    pieces.meshLayout = MeshLayout::Pieces;
    EXPECT_EQ(run(pieces), 8);
    EXPECT_TRUE(QFileInfo::exists(folder.filePath("keys-0119.obj")));
    // A closed solid of the sheet of the current frame for printing.
    ExportRequest solid = exportRequest(ExportRequest::Kind::Mesh, folder.filePath("solid.stl"),
                                        ExportRequest::Frames::Current);
    solid.thicken = true;
    solid.thicknessMm = 0.2;
    EXPECT_EQ(run(solid), 1);
    EXPECT_GT(QFileInfo(folder.filePath("solid.stl")).size(), 84);
    ExportRequest pdf =
        exportRequest(ExportRequest::Kind::CreasePattern, folder.filePath("cp.pdf"));
    pdf.rulings = true;
    EXPECT_EQ(run(pdf), 1);
    QFile pdfFile(pdf.path);
    ASSERT_TRUE(pdfFile.open(QIODevice::ReadOnly));
    const QByteArray pdfBytes = pdfFile.readAll();
    EXPECT_TRUE(pdfBytes.startsWith("%PDF-"));
    EXPECT_EQ(QString::fromLatin1(pdfBytes).count(QRegularExpression(R"(/Type\s*/Page\b(?!s))")),
              4);
    ExportRequest svg =
        exportRequest(ExportRequest::Kind::CreasePattern, folder.filePath("cp.svg"));
    svg.page.fitToDrawing = true;
    EXPECT_EQ(run(svg), 1);
    EXPECT_EQ(run(exportRequest(ExportRequest::Kind::MetricsTable, folder.filePath("m.csv"))), 1);
    QFile csv(folder.filePath("m.csv"));
    ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
    EXPECT_EQ(csv.readAll().count('\n'), document.frameCount() + 1);
    EXPECT_EQ(run(exportRequest(ExportRequest::Kind::ParametersTable, folder.filePath("p.csv"))),
              1);
    EXPECT_EQ(run(exportRequest(ExportRequest::Kind::MetricsChart, folder.filePath("c.png"))), 1);
    EXPECT_EQ(QImage(folder.filePath("c.png")).width(), qRound(160.0 * 150.0 / 25.4));
    // The animation: evaluated in the background, rendered from the view's camera.
    ExportRequest gif = exportRequest(ExportRequest::Kind::Animation, folder.filePath("a.gif"));
    gif.width = 160;
    gif.height = 120;
    EXPECT_EQ(run(gif), 1);
    QImageReader reader(gif.path);
    EXPECT_EQ(reader.imageCount(), 8);
    EXPECT_EQ(reader.size(), QSize(160, 120));
    // Refused before any work, with the reason.
    QString why;
    EXPECT_FALSE(window->startExport(
        exportRequest(ExportRequest::Kind::Mesh, folder.filePath("mesh.fold")), &why));
    EXPECT_TRUE(why.contains(".obj")) << why.toStdString();
    ExportRequest odd = exportRequest(ExportRequest::Kind::Animation, folder.filePath("odd.mp4"));
    odd.width = 161;
    EXPECT_FALSE(window->startExport(odd, &why));
    EXPECT_TRUE(why.contains("even")) << why.toStdString();
    ExportRequest margins =
        exportRequest(ExportRequest::Kind::CreasePattern, folder.filePath("x.pdf"));
    margins.page.marginMm = 200.0;
    EXPECT_FALSE(window->startExport(margins, &why));
    EXPECT_FALSE(QFileInfo::exists(folder.filePath("x.pdf")));
}

TEST_F(WorkbenchTest, OptimisingTheShapeOfAFrameRunsInTheBackgroundAndIsOneStep) {
    ASSERT_NE(window->actions().optimiseShape, nullptr);
    EXPECT_EQ(window->actions().optimiseShape->shortcut(),
              QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_J));
    document.setCurrentFrame(64);
    QTest::qWait(20);
    const double before = document.currentEvaluation().gap.mean;
    const int keys = document.keyFrameCount();
    ShapeOptimizerOptions options;
    options.maxEvaluations = 100;
    ASSERT_TRUE(window->optimiseShapeOfCurrentFrame(options));
    EXPECT_FALSE(window->optimiseShapeOfCurrentFrame(options));  // one task at a time
    ASSERT_TRUE(window->backgroundTask()->wait(120000));
    EXPECT_EQ(document.keyFrameCount(), keys + 1);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_TRUE(document.undoStack()->undoText().startsWith("Optimise the shape of frame 64"));
    EXPECT_LT(document.currentEvaluation().gap.mean, before - 0.05);
    document.undoStack()->undo();
    EXPECT_EQ(document.keyFrameCount(), keys);
}

TEST_F(WorkbenchTest, GeneratingTheMotionRunsInTheBackgroundAndIsOneStep) {
    ASSERT_NE(window->actions().generateMotion, nullptr);
    EXPECT_EQ(window->actions().generateMotion->shortcut(),
              QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_G));
    const Project before = document.project();
    MotionGenerationOptions options;
    options.maxKeyFrames = 3;  // one key between flat and final: enough to see it work
    options.shape.maxEvaluations = 60;
    options.verifyAtExportSampling = false;
    ASSERT_TRUE(window->generateMotion(options));
    EXPECT_FALSE(window->generateMotion(options));  // one task at a time
    ASSERT_TRUE(window->backgroundTask()->wait(240000));
    EXPECT_NE(document.project().keyFrames, before.keyFrames);
    EXPECT_LE(document.keyFrameCount(), 3);
    EXPECT_EQ(document.project().keyFrames.front().frame, 0);
    EXPECT_EQ(document.project().keyFrames.back().frame, before.keyFrames.back().frame);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_TRUE(document.undoStack()->undoText().startsWith("Generate the motion"));
    // The chart keeps the motion from before as its reference curve.
    EXPECT_EQ(window->findChild<MetricsChart*>()->comparisonFrameCount(), before.motion.frameCount);
    // Three key frames cannot fold the sphere within the tolerances: the note lists the frames
    // that miss and offers the same run with more key frames, which starts in the background.
    auto* note = window->findChild<QMessageBox*>("MotionGenerationNote");
    ASSERT_NE(note, nullptr);
    EXPECT_TRUE(note->text().contains("Frames that miss:\n  frame ")) << note->text().toStdString();
    EXPECT_TRUE(note->text().contains("Final state: ")) << note->text().toStdString();
    auto* more = note->findChild<QPushButton*>("AllowMoreKeyFrames");
    ASSERT_NE(more, nullptr);
    if (const char* folder = std::getenv("ROTAFOLD_SCREENSHOT_DIR")) {
        QTest::qWait(200);
        note->grab().save(QDir(folder).filePath("generation-note.png"));  // the guide's picture
    }
    EXPECT_EQ(more->text(), "Allow 7 Key Frames");
    more->click();
    EXPECT_TRUE(window->backgroundTask()->running());
    window->backgroundTask()->cancel();
    ASSERT_TRUE(window->backgroundTask()->wait(60000));
    EXPECT_EQ(document.undoStack()->count(), 1);  // cancelled: nothing more applied
    document.undoStack()->undo();
    EXPECT_EQ(document.project(), before);
    if (const char* folder = std::getenv("ROTAFOLD_SCREENSHOT_DIR")) {
        // The guide's picture: the bundled lamp shade (flat and final only), generated with the
        // defaults (half a minute).
        ASSERT_TRUE(window->newFromExample("lamp-shade-5.rfold"));
        document.waitForMotionEvaluation();
        ASSERT_TRUE(window->generateMotion(MotionGenerationOptions{}));
        ASSERT_TRUE(window->backgroundTask()->wait(240000));
        document.waitForMotionEvaluation();
        QTest::qWait(300);
        window->findChild<QDockWidget*>("MetricsDock")
            ->grab()
            .save(QDir(folder).filePath("metrics-generated.png"));
    }
}

TEST_F(WorkbenchTest, CancellingTheMotionGenerationChangesNothing) {
    const Project before = document.project();
    MotionGenerationOptions options;
    options.shape.maxEvaluations = 100000;
    ASSERT_TRUE(window->generateMotion(options));
    QTest::qWait(300);
    window->backgroundTask()->cancel();
    ASSERT_TRUE(window->backgroundTask()->wait(60000));
    EXPECT_EQ(document.project(), before);
    EXPECT_EQ(document.undoStack()->count(), 0);
}

TEST_F(WorkbenchTest, TheGenerationDialogRemembersItsOptions) {
    MotionGenerationOptions options = rememberedGenerationOptions();
    QTimer::singleShot(0, [] {
        auto* dialog = QApplication::activeModalWidget();
        ASSERT_NE(dialog, nullptr);
        EXPECT_EQ(dialog->objectName(), "MotionGenerationDialog");
        dialog->findChild<QDoubleSpinBox*>("MeanGapTolerance")->setValue(0.2);
        dialog->findChild<QSpinBox*>("MaxKeyFrames")->setValue(6);
        auto* mayMove = dialog->findChild<QCheckBox*>("FinalFoldMayMove");
        ASSERT_NE(mayMove, nullptr);
        EXPECT_TRUE(mayMove->isChecked());  // the default: fold to where the seam closes
        mayMove->setChecked(false);
        dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->click();
    });
    ASSERT_TRUE(
        askGenerationOptions(window.get(), document.project().motion.paperThickness, options));
    EXPECT_DOUBLE_EQ(options.meanGapTolerance, 0.2);
    EXPECT_EQ(options.maxKeyFrames, 6);
    EXPECT_FALSE(options.finalFoldMayMove);
    const MotionGenerationOptions remembered = rememberedGenerationOptions();
    EXPECT_DOUBLE_EQ(remembered.meanGapTolerance, 0.2);
    EXPECT_EQ(remembered.maxKeyFrames, 6);
    EXPECT_FALSE(remembered.finalFoldMayMove);
    EXPECT_EQ(remembered.shape.maxEvaluations, options.shape.maxEvaluations);
}

TEST_F(WorkbenchTest, TheExportDialogDescribesTheExport) {
    ExportDialog dialog("/tmp/out", "sphere");
    EXPECT_EQ(dialog.pathEdit()->text(), "/tmp/out/sphere.fold");
    dialog.kindBox()->setCurrentIndex(
        dialog.kindBox()->findData(static_cast<int>(ExportRequest::Kind::CreasePattern)));
    EXPECT_EQ(dialog.pathEdit()->text(), "/tmp/out/sphere.pdf");
    dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData("svg"));
    EXPECT_EQ(dialog.pathEdit()->text(), "/tmp/out/sphere.svg");
    auto* page = dialog.findChild<QComboBox*>("ExportPageSize");
    page->setCurrentIndex(page->findData("A3"));
    dialog.findChild<QCheckBox*>("ExportLandscape")->setChecked(true);
    dialog.findChild<QComboBox*>("ExportStyle")->setCurrentIndex(1);
    dialog.findChild<QCheckBox*>("ExportRulings")->setChecked(true);
    ExportRequest request = dialog.request();
    EXPECT_EQ(request.kind, ExportRequest::Kind::CreasePattern);
    EXPECT_DOUBLE_EQ(request.page.widthMm, 420.0);
    EXPECT_DOUBLE_EQ(request.page.heightMm, 297.0);
    EXPECT_EQ(request.style.mountainValley, MountainValleyStyle::Dashes);
    EXPECT_TRUE(request.rulings);
    // An animation is never of the current frame alone.
    dialog.kindBox()->setCurrentIndex(
        dialog.kindBox()->findData(static_cast<int>(ExportRequest::Kind::Animation)));
    EXPECT_EQ(dialog.request().frames, ExportRequest::Frames::All);
    EXPECT_EQ(dialog.pathEdit()->text(), "/tmp/out/sphere.gif");
    // Round trip through setRequest and the remembered settings.
    request.path = "/tmp/out/other.svg";
    ExportDialog::remember(request);
    const ExportRequest remembered = ExportDialog::remembered("/tmp/out", "sphere");
    EXPECT_EQ(remembered.path, "/tmp/out/sphere.svg");
    ExportDialog again("/tmp/out", "sphere");
    again.setRequest(remembered);
    const ExportRequest shown = again.request();
    EXPECT_EQ(shown.kind, request.kind);
    EXPECT_DOUBLE_EQ(shown.page.widthMm, 420.0);
    EXPECT_EQ(shown.style.mountainValley, MountainValleyStyle::Dashes);
    EXPECT_TRUE(shown.rulings);
}

// The mesh options: only those the layout and format use are enabled, and they reach the job.
TEST_F(WorkbenchTest, TheExportDialogsMeshOptionsFollowTheLayoutAndFormat) {
    ExportDialog dialog("/tmp/out", "sphere");
    dialog.kindBox()->setCurrentIndex(
        dialog.kindBox()->findData(static_cast<int>(ExportRequest::Kind::Mesh)));
    auto* layout = dialog.findChild<QComboBox*>("ExportMeshLayout");
    auto* edge = dialog.findChild<QDoubleSpinBox*>("ExportEdgeLength");
    auto* thicken = dialog.findChild<QCheckBox*>("ExportThicken");
    auto* thickness = dialog.findChild<QDoubleSpinBox*>("ExportThickness");
    auto* lines = dialog.findChild<QCheckBox*>("ExportCreaseLines");
    auto* fps = dialog.findChild<QDoubleSpinBox*>("ExportMeshFps");
    ASSERT_TRUE(layout && edge && thicken && thickness && lines && fps);
    dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData("stl"));
    EXPECT_TRUE(thicken->isEnabled());
    EXPECT_FALSE(thickness->isEnabled());
    EXPECT_FALSE(lines->isEnabled());
    thicken->setChecked(true);
    EXPECT_TRUE(thickness->isEnabled());
    thickness->setValue(0.25);
    edge->setValue(6.0);
    ExportRequest request = dialog.request();
    EXPECT_EQ(request.meshLayout, MeshLayout::Sheet);
    ExportJob job = exportJob(request, document.project(), 0);
    EXPECT_DOUBLE_EQ(job.thicknessMm, 0.25);
    EXPECT_DOUBLE_EQ(job.sheet.edgeLength, 6.0);
    // glTF: crease lines and a frame rate, no thickness.
    dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData("glb"));
    EXPECT_FALSE(thicken->isEnabled());
    EXPECT_TRUE(lines->isEnabled() && fps->isEnabled());
    lines->setChecked(false);
    fps->setValue(30.0);
    job = exportJob(dialog.request(), document.project(), 0);
    EXPECT_DOUBLE_EQ(job.thicknessMm, 0.0);
    EXPECT_FALSE(job.creaseLines);
    EXPECT_DOUBLE_EQ(job.animation.framesPerSecond, 30.0);
    // The pieces: none of the sheet's options.
    layout->setCurrentIndex(layout->findData(static_cast<int>(MeshLayout::Pieces)));
    EXPECT_FALSE(edge->isEnabled() || lines->isEnabled() || fps->isEnabled());
    EXPECT_EQ(exportJob(dialog.request(), document.project(), 0).mesh, MeshLayout::Pieces);
    // Remembered between sessions.
    request = dialog.request();
    ExportDialog::remember(request);
    const ExportRequest remembered = ExportDialog::remembered("/tmp/out", "sphere");
    EXPECT_EQ(remembered.meshLayout, MeshLayout::Pieces);
    EXPECT_DOUBLE_EQ(remembered.edgeLengthMm, 6.0);
    EXPECT_FALSE(remembered.creaseLines);
}

TEST_F(WorkbenchTest, APoseDragAtAnInterpolatedFrameAddsTheKeyFrameInTheSameStep) {
    document.setCurrentFrame(90);
    QTest::qWait(20);
    const Project original = document.project();
    drag(window->viewport(), window->viewport()->rect().center(), QPoint(0, 25), 6, Qt::LeftButton,
         Qt::ControlModifier);
    ASSERT_EQ(document.keyFrameCount(), static_cast<int>(original.keyFrames.size()) + 1);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_EQ(document.undoStack()->undoText(), "Edit frame 90 (made a key frame)");
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), original);
}

TEST_F(WorkbenchTest, SpaceInThe3DViewPlaysAndTheModeActionSwitchesDragging) {
    // Shortcuts reach only the active window.
    window->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(window.get()));
    window->viewport()->setFocus();
    document.setCurrentFrame(0);
    QTest::keyClick(window->viewport(), Qt::Key_Space);
    EXPECT_TRUE(window->timeline()->isPlaying());
    QTest::keyClick(window->viewport(), Qt::Key_Space);
    EXPECT_FALSE(window->timeline()->isPlaying());
    // With "Drag Moves Segment" on, a plain drag moves the segment instead of the camera.
    document.setCurrentFrame(60);
    window->actions().poseMode->setChecked(true);
    EXPECT_TRUE(window->viewport()->poseDragMode());
    const SegmentPose before = document.project().keyFrames[keyIndexAt(60)].pose;
    drag(window->viewport(), window->viewport()->rect().center(), QPoint(20, 0));
    EXPECT_FALSE(document.project().keyFrames[keyIndexAt(60)].pose == before);
    window->actions().poseMode->setChecked(false);
    EXPECT_FALSE(window->viewport()->poseDragMode());
}

// The history pane lists every edit by its text; selecting an entry goes back to that state.
TEST_F(WorkbenchTest, TheHistoryListsEveryEditAndSelectingAnEntryGoesBackThere) {
    const Project opened = document.project();
    document.setCurrentFrame(81);
    QTest::qWait(20);
    QWidget* chart = window->parameterGraphs()->plot(Profile::FoldAngle);
    drag(chart, window->parameterGraphs()->controlPointPosition(Profile::FoldAngle, 1).toPoint(),
         QPoint(0, -20));
    document.setCurrentFrame(90);
    window->actions().addKeyFrame->trigger();
    drag(window->viewport(), window->viewport()->rect().center(), QPoint(15, 5), 5, Qt::LeftButton,
         Qt::ControlModifier);
    window->actions().optimisePose->trigger();
    const Project edited = document.project();
    QUndoView* history = window->undoView();
    ASSERT_EQ(history->model()->rowCount(), 5);  // "<opened>" and four edits
    EXPECT_EQ(history->model()->index(1, 0).data().toString(),
              "Change fold angle at point 2 of key frame 81");
    EXPECT_EQ(history->model()->index(2, 0).data().toString(), "Add frame 90 as key frame");
    EXPECT_EQ(history->model()->index(3, 0).data().toString(), "Move the segment of key frame 90");
    EXPECT_TRUE(history->model()->index(4, 0).data().toString().startsWith(
        "Optimise the pose of key frame 90"));
    if (const char* folder = std::getenv("ROTAFOLD_SCREENSHOT_DIR")) {
        window->findChild<QDockWidget*>("UndoHistoryDock")->raise();
        QTest::qWait(50);
        window->findChild<QDockWidget*>("UndoHistoryDock")
            ->grab()
            .save(QDir(folder).filePath("pane-undohistory.png"));
    }
    history->setCurrentIndex(history->model()->index(0, 0));
    EXPECT_EQ(document.project(), opened);
    history->setCurrentIndex(history->model()->index(4, 0));
    EXPECT_EQ(document.project(), edited);
}

TEST_F(WorkbenchTest, TheWholeDockLayoutSurvivesARestart) {
    QDockWidget* metrics = window->findChild<QDockWidget*>("MetricsDock");
    QDockWidget* graphs = window->findChild<QDockWidget*>("ParameterGraphsDock");
    QDockWidget* crease = window->findChild<QDockWidget*>("CreaseEditorDock");
    metrics->hide();
    window->addDockWidget(Qt::LeftDockWidgetArea, graphs);
    crease->setFloating(true);
    QTest::qWait(50);
    window->close();
    window = std::make_unique<MainWindow>(&document);
    window->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
    EXPECT_TRUE(window->findChild<QDockWidget*>("MetricsDock")->isHidden());
    EXPECT_EQ(window->dockWidgetArea(window->findChild<QDockWidget*>("ParameterGraphsDock")),
              Qt::LeftDockWidgetArea);
    EXPECT_TRUE(window->findChild<QDockWidget*>("CreaseEditorDock")->isFloating());
    window->resetLayout();
    EXPECT_FALSE(window->findChild<QDockWidget*>("MetricsDock")->isHidden());
    EXPECT_FALSE(window->findChild<QDockWidget*>("CreaseEditorDock")->isFloating());
}

TEST_F(WorkbenchTest, OneSegmentModeHidesTheOtherSegments) {
    auto paper = [this] {
        const QImage image = window->viewport()->grabFramebuffer();
        int count = 0;
        for (int y = 0; y < image.height(); ++y) {
            for (int x = 0; x < image.width(); ++x) {
                const QRgb p = image.pixel(x, y);
                count += (qRed(p) - qBlue(p) > 20 || qBlue(p) - qRed(p) > 40) ? 1 : 0;
            }
        }
        return count;
    };
    document.setCurrentFrame(60);
    QTest::qWait(20);
    const int all = paper();
    window->actions().othersHidden->trigger();
    QTest::qWait(20);
    const int one = paper();
    EXPECT_LT(one, all / 2);
    EXPECT_GT(one, all / 12);
    window->actions().othersSolid->trigger();
    QTest::qWait(20);
    EXPECT_EQ(paper(), all);
}

}  // namespace
}  // namespace rotafold::ui
