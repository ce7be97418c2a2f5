// The crease editor's rulings mode and the control panel's ruling table (issue 21): a ruling
// drag changes the 3D mesh, is one undo step, and undo restores the rendered pixels exactly;
// File ▸ Import of the prototype's files.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>
#include <numbers>

#include "rotafold/ui/control_panel.h"
#include "rotafold/ui/crease_editor.h"
#include "rotafold/ui/prototype_import.h"
#include "rotafold/ui/workbench_actions.h"
#include "ui/workbench_fixture.h"
#include "wrapped_text.h"

namespace rotafold::ui {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class RulingsMode : public WorkbenchTest {
protected:
    void SetUp() override {
        WorkbenchTest::SetUp();
        window->creaseEditor()->shapeMode()->setCurrentIndex(1);
        canvas = window->creaseEditor()->canvas();
        ASSERT_TRUE(canvas->rulingsMode());
    }
    CreaseCanvas* canvas = nullptr;
};

TEST_F(RulingsMode, ARulingDragTurnsTheRulingAsOneUndoStepThatUndoRestoresExactly) {
    document.setCurrentFrame(81);  // a folded key frame
    QTest::qWait(20);
    const int key = document.currentKeyFrame();
    ASSERT_GE(key, 0);
    const Project original = document.project();
    const auto before = shownVertices();
    const QImage beforeImage = window->viewport()->grabFramebuffer();
    const int commands = document.undoStack()->count();
    ASSERT_EQ(canvas->rulingHandleCount(), original.rulingControlCount());

    const RulingHandle handle{4, Side::Left};
    const double angleBefore = canvas->shownRulings().leftAngle[4];
    const QPoint from = canvas->rulingHandlePosition(handle).toPoint();
    const QPoint to = canvas->rulingHandlePosition(handle, angleBefore + 3.0 * kDeg).toPoint();
    drag(canvas, from, to - from, 6);
    // The user guide's pictures of the rulings mode (docs/images), made when asked for.
    if (const QByteArray folder = qgetenv("ROTAFOLD_GUIDE_PICTURES"); !folder.isEmpty()) {
        QTest::qWait(100);
        window->grab().save(QString(folder) + "/rulings-mode.png");
        window->creaseEditor()->grab().save(QString(folder) + "/rulings-mode-editor.png");
        window->controlPanel()->grab().save(QString(folder) + "/rulings-mode-table.png");
    }

    ASSERT_TRUE(document.project().keyFrames[key].rulings) << "the key frame is designed by its "
                                                              "rulings now";
    const double reached = canvas->shownRulings().leftAngle[4];
    EXPECT_NEAR(reached, canvas->rulingAngleTowards(handle, to), 0.02 * kDeg)
        << "the ruling follows the mouse";
    EXPECT_GT(std::abs(reached - angleBefore), 1.0 * kDeg);
    EXPECT_EQ(document.undoStack()->count(), commands + 1) << "the drag is one undo step";
    EXPECT_GT(largestMove(before, shownVertices()), 0.01) << "the 3D mesh did not change";
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), original);
    EXPECT_EQ(largestMove(before, shownVertices()), 0.0);
    EXPECT_EQ(window->viewport()->grabFramebuffer(), beforeImage)
        << "undo restores the rendered pixels";
}

TEST_F(RulingsMode, ARulingDragOnAnInterpolatedFrameMakesItAKeyFrameInTheSameStep) {
    document.setCurrentFrame(64);
    QTest::qWait(20);
    ASSERT_LT(document.currentKeyFrame(), 0);
    const Project original = document.project();
    const int commands = document.undoStack()->count();
    const QPoint from = canvas->rulingHandlePosition({3, Side::Right}).toPoint();
    drag(canvas, from, QPoint(4, 3), 4);
    EXPECT_GE(document.currentKeyFrame(), 0);
    EXPECT_EQ(document.undoStack()->count(), commands + 1);
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), original);
}

TEST_F(RulingsMode, TheRulingTableEditsARulingAndShowsTheForm) {
    document.setCurrentFrame(81);
    QTest::qWait(20);
    const int key = document.currentKeyFrame();
    QTableWidget* table = window->controlPanel()->rulingTable();
    ASSERT_EQ(table->rowCount(), document.project().rulingControlCount());
    const double left = table->item(2, 1)->text().toDouble();
    table->item(2, 1)->setText(QString::number(left + 1.5, 'f', 3));
    ASSERT_TRUE(document.project().keyFrames[key].rulings);
    EXPECT_NEAR(document.project().keyFrames[key].rulings->leftAngle[2], (left + 1.5) * kDeg,
                0.01 * kDeg);
    EXPECT_NEAR(table->item(2, 1)->text().toDouble(), left + 1.5, 0.02);
    EXPECT_TRUE(window->controlPanel()->rulingForm()->text().contains("Designed by its rulings"));
    // The number of ruling control points is a setting (one undo step with the resampling).
    window->controlPanel()->rulingControlPoints()->setValue(5);
    EXPECT_EQ(table->rowCount(), 5);
    EXPECT_EQ(document.project().keyFrames[key].rulings->leftAngle.size(), 5u);
    window->actions().undo->trigger();
    EXPECT_EQ(table->rowCount(), 9);
}

TEST_F(RulingsMode, ARefusedDragKeepsTheLastValidStateAndSaysWhy) {
    document.setCurrentFrame(81);
    QTest::qWait(20);
    const Project original = document.project();
    const int commands = document.undoStack()->count();
    // Ruling 5 on the left turned to 170°: its neighbours cross it inside the paper.
    const RulingHandle handle{4, Side::Left};
    const QPoint from = canvas->rulingHandlePosition(handle).toPoint();
    const QPoint to = canvas->rulingHandlePosition(handle, 170.0 * kDeg).toPoint();
    drag(canvas, from, to - from, 1);
    EXPECT_EQ(document.project(), original) << "the last valid state stays";
    EXPECT_EQ(document.undoStack()->count(), commands);
    auto* status = window->creaseEditor()->findChild<WrappedText*>("CreaseEditorStatus");
    ASSERT_NE(status, nullptr);
    EXPECT_TRUE(status->text().contains("Not applied")) << status->text().toStdString();
    EXPECT_TRUE(status->text().contains("cross")) << status->text().toStdString();
}

}  // namespace
}  // namespace rotafold::ui

namespace rotafold::ui {
namespace {

TEST_F(WorkbenchTest, ThePrototypeImportDialogShowsTheMappingOrWhyNot) {
    PrototypeImportDialog dialog(window.get());
    dialog.segments()->setValue(4);
    dialog.curveFile()->setText(ROTAFOLD_TEST_DATA_DIR "/prototype/P1.txt");
    // The pose file beside it is found by the prototype's naming.
    EXPECT_TRUE(dialog.poseFile()->text().endsWith("P1_m2m3.txt"));
    ASSERT_TRUE(dialog.imported()) << dialog.report()->toPlainText().toStdString();
    EXPECT_TRUE(dialog.report()->toPlainText().contains("mode B"));
    EXPECT_EQ(dialog.imported()->project.pattern.segmentCount, 4);
    // The user guide's picture of the dialog (docs/images), made when asked for.
    if (const QByteArray folder = qgetenv("ROTAFOLD_GUIDE_PICTURES"); !folder.isEmpty()) {
        dialog.show();
        QTest::qWait(100);
        dialog.grab().save(QString(folder) + "/prototype-import-dialog.png");
        dialog.hide();
    }
    dialog.segments()->setValue(6);
    EXPECT_FALSE(dialog.imported());
    EXPECT_TRUE(dialog.report()->toPlainText().contains("Not importable"));
    dialog.curveFile()->setText(ROTAFOLD_TEST_DATA_DIR "/prototype/rulings000.txt");
    EXPECT_FALSE(dialog.imported());
}

TEST_F(WorkbenchTest, APrototypeRulingFileDesignsTheCurrentFrameInOneStep) {
    document.setCurrentFrame(119);
    const Project original = document.project();
    bool ok = true;
    QString message =
        importRulingFile(document, ROTAFOLD_TEST_DATA_DIR "/prototype/rulings000.txt", &ok);
    EXPECT_FALSE(ok);
    EXPECT_TRUE(message.contains("between 2° and 178°")) << message.toStdString();
    EXPECT_EQ(document.project(), original);
    message = importRulingFile(document, ROTAFOLD_TEST_DATA_DIR "/prototype/rulings003.txt", &ok);
    EXPECT_TRUE(ok) << message.toStdString();
    EXPECT_TRUE(document.project().keyFrames[document.currentKeyFrame()].rulings);
    EXPECT_EQ(document.undoStack()->count(), 1);
    window->actions().undo->trigger();
    EXPECT_EQ(document.project(), original);
}

}  // namespace
}  // namespace rotafold::ui
