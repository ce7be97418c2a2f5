#pragma once
// The workbench fixture of the UI tests: the main window on the hand-made sphere, shown and
// evaluated, with helpers to read the 3D view and to drag with the mouse.

#include <gtest/gtest.h>

#include <QSettings>
#include <QTest>
#include <memory>
#include <vector>

#include "rotafold/model/document.h"
#include "rotafold/ui/main_window.h"
#include "rotafold/ui/viewport_3d.h"

namespace rotafold::ui {

class WorkbenchTest : public ::testing::Test {
protected:
    void SetUp() override {
        QSettings().clear();
        window = std::make_unique<MainWindow>(&document);
        ASSERT_TRUE(window->openFile(ROTAFOLD_HANDMADE_SPHERE_FILE));
        window->resize(1400, 900);
        window->show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
        QTest::qWait(50);
        ASSERT_TRUE(document.waitForMotionEvaluation());
    }
    void TearDown() override {
        document.undoStack()->setClean();  // no "save changes?" question
        window->close();
    }

    int keyIndexAt(int frame) const { return document.project().keyFrameAt(frame); }

    // Every copy's vertices as shown in the 3D view.
    std::vector<Eigen::Vector3d> shownVertices() const {
        std::vector<Eigen::Vector3d> vertices;
        const int count = static_cast<int>(document.currentEvaluation().shape.vertices3d.size());
        for (int copy = 0; copy < window->viewport()->shownCopyCount(); ++copy) {
            for (int v = 0; v < count; ++v) {
                vertices.push_back(window->viewport()->shownVertex(copy, v));
            }
        }
        return vertices;
    }

    static double largestMove(const std::vector<Eigen::Vector3d>& a,
                              const std::vector<Eigen::Vector3d>& b) {
        if (a.size() != b.size()) {
            return 1e300;
        }
        double largest = 0.0;
        for (std::size_t k = 0; k < a.size(); ++k) {
            largest = std::max(largest, (a[k] - b[k]).norm());
        }
        return largest;
    }

    // A left-button drag in `widget` from `from` by `by`, in `steps` moves.
    static void drag(QWidget* widget, QPoint from, QPoint by, int steps = 8,
                     Qt::MouseButton button = Qt::LeftButton,
                     Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
        QTest::mousePress(widget, button, modifiers, from);
        for (int k = 1; k <= steps; ++k) {
            QTest::mouseMove(widget, from + by * k / steps);
        }
        QTest::mouseRelease(widget, button, modifiers, from + by);
    }

    model::Document document;
    std::unique_ptr<MainWindow> window;
};

}  // namespace rotafold::ui
