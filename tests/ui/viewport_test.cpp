// The 3D view of the bundled example under Xvfb: not blank, both paper colours, picking.
#include <gtest/gtest.h>

#include <numbers>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QImage>
#include <QMessageBox>
#include <QSettings>
#include <QTest>
#include <QTimer>

#include "rotafold/model/document.h"
#include "rotafold/ui/main_window.h"
#include "rotafold/ui/viewport_3d.h"

namespace rotafold::ui {
namespace {

struct ColourCounts {
    double front = 0.0, back = 0.0;  // fractions of the image
    int distinct = 0;
};

// Classifies pixels by chroma: the front paper is warm (red > blue), the back paper blue;
// the grey-blue background and grey lines are neither.
ColourCounts countColours(const QImage& image) {
    ColourCounts counts;
    QSet<QRgb> seen;
    const double total = static_cast<double>(image.width()) * image.height();
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QRgb p = image.pixel(x, y);
            seen.insert(p);
            const int r = qRed(p), b = qBlue(p);
            if (r - b > 20 && r > 60) {
                counts.front += 1.0;
            } else if (b - r > 40) {
                counts.back += 1.0;
            }
        }
    }
    counts.front /= total;
    counts.back /= total;
    counts.distinct = static_cast<int>(seen.size());
    return counts;
}

class ViewportTest : public ::testing::Test {
protected:
    void SetUp() override {
        QSettings().clear();  // every test starts from the default layout
        window = std::make_unique<MainWindow>(&document);
        ASSERT_TRUE(window->openFile(ROTAFOLD_HANDMADE_SPHERE_FILE));
        window->resize(1000, 750);
        window->show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
        QTest::qWait(50);
    }

    QImage render() { return window->viewport()->grabFramebuffer(); }

    void showKeyFrame(const char* name) {
        for (int k = 0; k < document.keyFrameCount(); ++k) {
            if (document.project().keyFrames[k].name == name) {
                window->keyFrameSelector()->setCurrentIndex(k);
            }
        }
        ASSERT_EQ(document.project().keyFrames[document.currentKeyFrame()].name, name);
    }

    model::Document document;
    std::unique_ptr<MainWindow> window;
};

TEST_F(ViewportTest, FinalKeyFrameIsShownFirstWithBothPaperColours) {
    EXPECT_EQ(document.currentKeyFrame(), document.keyFrameCount() - 1);
    EXPECT_EQ(window->keyFrameSelector()->count(), 8);
    const QImage image = render();
    ASSERT_FALSE(image.isNull());
    const ColourCounts counts = countColours(image);
    EXPECT_GT(counts.distinct, 200) << "the view is blank";
    EXPECT_GT(counts.front, 0.01);
    EXPECT_GT(counts.back, 0.01);
}

TEST_F(ViewportTest, FlatSheetShowsFrontFromAboveAndBackFromBelow) {
    showKeyFrame("flat");
    window->viewport()->setViewDirection(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
    const ColourCounts above = countColours(render());
    EXPECT_GT(above.front, 0.15);
    EXPECT_LT(above.back, 0.005);
    window->viewport()->setViewDirection(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
    const ColourCounts below = countColours(render());
    EXPECT_GT(below.back, 0.15);
    EXPECT_LT(below.front, 0.005);
}

TEST_F(ViewportTest, PickAtTheCentreOfASegmentReturnsThatSegment) {
    for (const char* name : {"flat", "dome"}) {
        showKeyFrame(name);
        window->viewport()->setViewDirection(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
        render();
        const FrameEvaluation& frame = document.currentEvaluation();
        const KeyFrame& key = document.project().keyFrames[document.currentKeyFrame()];
        const int segments = document.project().pattern.segmentCount;
        for (int k = 0; k < segments; ++k) {
            // The middle of the crease: inside the segment whatever the fold.
            const int middle = frame.shape.creaseSampleCount / 2;
            const Eigen::Vector3d point =
                segmentCopyTransform(key.pose, k, segments) *
                frame.shape.vertices3d[frame.shape.rulingsLeft[middle].endVertex];
            const Eigen::Vector3d crease =
                segmentCopyTransform(key.pose, k, segments) * frame.shape.vertices3d[middle];
            const QPointF position = window->viewport()->projectToWidget(0.5 * (point + crease));
            EXPECT_EQ(window->viewport()->pickSegment(position.toPoint()), k)
                << name << " segment " << k;
        }
        EXPECT_EQ(window->viewport()->pickSegment(QPoint(2, 2)), -1);
    }
}

double differingFraction(const QImage& a, const QImage& b) {
    if (a.size() != b.size()) {
        return 1.0;
    }
    int differing = 0;
    for (int y = 0; y < a.height(); ++y) {
        for (int x = 0; x < a.width(); ++x) {
            differing += a.pixel(x, y) != b.pixel(x, y) ? 1 : 0;
        }
    }
    return static_cast<double>(differing) / (a.width() * a.height());
}

TEST_F(ViewportTest, DraggingRotatesTheCameraAndResetRestoresIt) {
    Viewport3D* view = window->viewport();
    // The framing depends on the view's size, which the dock layout settles after opening.
    view->resetCamera();
    const QImage before = render();
    const QPoint centre = view->rect().center();
    QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, centre);
    for (int step = 1; step <= 10; ++step) {
        QTest::mouseMove(view, centre + QPoint(12 * step, -4 * step));
    }
    QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, centre + QPoint(120, -40));
    const QImage rotated = render();
    EXPECT_GT(differingFraction(before, rotated), 0.02) << "the drag did not move the camera";
    view->resetCamera();
    EXPECT_LT(differingFraction(before, render()), 0.001);
}

TEST_F(ViewportTest, TheDockLayoutIsRestoredInTheNextSession) {
    window->viewportDock()->setFloating(true);
    QTest::qWait(50);
    window->close();
    window = std::make_unique<MainWindow>(&document);
    EXPECT_TRUE(window->viewportDock()->isFloating());
    window->viewportDock()->setFloating(false);
    window->close();
}

TEST_F(ViewportTest, FloatingTheDockKeepsRendering) {
    window->viewportDock()->setFloating(true);
    QTest::qWait(100);
    const ColourCounts counts = countColours(render());
    EXPECT_GT(counts.distinct, 200);
    window->viewportDock()->setFloating(false);
    QTest::qWait(100);
    EXPECT_GT(countColours(render()).distinct, 200);
}

// Pixels of one colour class: within `tolerance` of `colour` in every channel.
double fractionNear(const QImage& image, const QColor& colour, int tolerance) {
    double count = 0.0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QRgb p = image.pixel(x, y);
            if (std::abs(qRed(p) - colour.red()) <= tolerance &&
                std::abs(qGreen(p) - colour.green()) <= tolerance &&
                std::abs(qBlue(p) - colour.blue()) <= tolerance) {
                count += 1.0;
            }
        }
    }
    return count / (static_cast<double>(image.width()) * image.height());
}

// The closed fan passes through itself (see the core collision tests): its colliding faces are
// drawn in the collision colour; the dome has none.
TEST_F(ViewportTest, CollidingFacesAreShownInTheWarningColour) {
    showKeyFrame("closed");
    QTest::qWait(50);
    ASSERT_FALSE(document.currentEvaluation().collisions.empty());
    EXPECT_GT(fractionNear(render(), Viewport3D::collisionColour(), 60), 0.005);
    showKeyFrame("dome");
    QTest::qWait(50);
    EXPECT_EQ(fractionNear(render(), Viewport3D::collisionColour(), 60), 0.0);
}

// Boundary creases coloured by the gap, with a legend whose range follows the frame's largest
// gap; switched off, neither is drawn.
TEST_F(ViewportTest, GapColoursAndLegend) {
    showKeyFrame("dome");
    QTest::qWait(50);
    EXPECT_DOUBLE_EQ(window->viewport()->gapLegendMaximum(), 2.0);  // max gap 1.666 mm
    const QColor green = Viewport3D::gapColour(0.0);
    const double withLegend = fractionNear(render(), green, 30);
    EXPECT_GT(withLegend, 0.0005);  // the legend's lower end and the well-closed crease ends
    showKeyFrame("closed");
    QTest::qWait(50);
    EXPECT_DOUBLE_EQ(window->viewport()->gapLegendMaximum(), 0.2);  // max gap 0.173 mm
    window->gapColoursAction()->setChecked(false);
    QTest::qWait(50);
    EXPECT_EQ(window->viewport()->gapLegendMaximum(), 0.0);
    EXPECT_EQ(fractionNear(render(), green, 30), 0.0);
    window->gapColoursAction()->setChecked(true);
    // The flat sheet is closed everywhere: no legend.
    showKeyFrame("flat");
    QTest::qWait(50);
    EXPECT_EQ(window->viewport()->gapLegendMaximum(), 0.0);
}

// Crease A folded at 60° with τ = 3e-3 has crossing rulings (MATH.md §7 test 11): they are drawn
// in the warning colour on every copy.
TEST_F(ViewportTest, CrossingRulingsAreDrawnInTheWarningColour) {
    EXPECT_EQ(fractionNear(render(), Viewport3D::crossingColour(), 25), 0.0);
    Project project = document.project();
    KeyFrame& key = project.keyFrames.back();
    for (double& rho : key.fold.foldAngle) {
        rho = 60.0 * std::numbers::pi / 180.0;
    }
    for (double& tau : key.fold.torsion) {
        tau = 3e-3;
    }
    document.setProject(project, QString());
    QTest::qWait(50);
    ASSERT_GT(document.currentEvaluation().metrics.rulingCrossingCount(), 0);
    EXPECT_GT(fractionNear(render(), Viewport3D::crossingColour(), 25), 5e-5);
}

TEST_F(ViewportTest, OpeningABadFileKeepsTheProject) {
    const Project before = document.project();
    // openFile shows a modal message box: close it whenever it is up.
    QString shown;
    QTimer closer;
    QObject::connect(&closer, &QTimer::timeout, [&shown] {
        if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
            shown = box->text() + "\n" + box->informativeText();
            box->done(QMessageBox::Ok);
        }
    });
    closer.start(20);
    EXPECT_FALSE(window->openFile(ROTAFOLD_TEST_DATA_DIR "/bad/not-json.rfold"));
    closer.stop();
    // The message names the file and says what is wrong.
    EXPECT_TRUE(shown.contains("not-json.rfold")) << shown.toStdString();
    EXPECT_TRUE(shown.contains("not valid JSON at line 1")) << shown.toStdString();
    EXPECT_EQ(document.project(), before);
}

TEST_F(ViewportTest, AnEditRedrawsTheViewAndEditUndoRestoresIt) {
    showKeyFrame("dome");
    const QImage before = render();
    EXPECT_FALSE(window->isWindowModified());
    const int dome = document.currentKeyFrame();
    document.setFoldAngle(dome, 2, 1.2);  // much less folded in the middle of the crease
    const QImage edited = render();
    EXPECT_NE(edited, before) << "the 3D view did not follow the edit";
    EXPECT_TRUE(window->isWindowModified());
    // Edit ▸ Undo names the command and restores the frame exactly.
    QAction* undo = nullptr;
    for (QAction* action : window->findChildren<QAction*>()) {
        if (action->text().contains("Change fold angle at point 3 of key frame 60")) {
            undo = action;
        }
    }
    ASSERT_NE(undo, nullptr) << "no Undo action with the command's text";
    EXPECT_EQ(undo->shortcut(), QKeySequence(QKeySequence::Undo));
    undo->trigger();
    EXPECT_FALSE(window->isWindowModified());
    EXPECT_EQ(render(), before);
}

}  // namespace
}  // namespace rotafold::ui
