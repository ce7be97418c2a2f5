// Motion ▸ Make It Fold… (issue 37): on a design whose final state cannot close, the search runs
// in the background, its alternatives are shown with what they change and a 3D preview of the
// closed state, and applying one replaces the pattern and the key frames as one undo step; the
// options dialog refuses what cannot be used.

#include <gtest/gtest.h>

#include <QAction>
#include <QCheckBox>
#include <QCoreApplication>
#include <QDialog>
#include <QDir>
#include <QDoubleSpinBox>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QStatusBar>
#include <QTest>
#include <QTimer>

#include "rotafold/design_corpus.h"
#include "rotafold/motion_generator.h"
#include "rotafold/repair.h"
#include "rotafold/ui/background_task.h"
#include "rotafold/ui/repair_dialog.h"
#include "rotafold/ui/search_options_dialogs.h"
#include "rotafold/ui/workbench_tasks.h"
#include "workbench_fixture.h"

namespace rotafold::ui {
namespace {

TEST_F(WorkbenchTest, MakeItFoldShowsAlternativesWithAPreviewAndAppliesOneAsOneStep) {
    ASSERT_NE(window->actions().makeItFold, nullptr);
    EXPECT_EQ(window->actions().makeItFold->shortcut(),
              QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_M));
    // Corpus design d19 (seed 1): eleven segments, its boundary creases curved; no state of it
    // closes (the corpus acceptance test's independent search agrees).
    const Project design = makeDesignCorpus(DesignCorpusOptions{})[19].project;
    document.setProject(design, QString());
    ASSERT_TRUE(document.waitForMotionEvaluation());
    // The 120 frames of each pattern applied, undone and redone are not what this test looks
    // at (minutes under the sanitizers, and still running when the test ends).
    document.setBackgroundEvaluation(false);
    // A smaller search than the default, so that the test stays short under the sanitizers.
    RepairOptions options;
    options.generation.closedStateSearch.evaluationsPerRun = 400;
    options.evaluationsToClose = 900;
    options.evaluationsToDrawBack = 300;
    options.threads = 2;
    RepairDialog* dialog = nullptr;
    QObject::connect(window->tasks(), &WorkbenchTasks::repairShown, window.get(),
                     [&dialog](QDialog* shown) { dialog = qobject_cast<RepairDialog*>(shown); });
    ASSERT_TRUE(window->makeItFold(options));
    EXPECT_FALSE(window->makeItFold(options));  // one long task at a time
    ASSERT_TRUE(window->backgroundTask()->wait(600000));
    QTest::qWait(50);
    ASSERT_NE(dialog, nullptr);
    const Repair& repair = dialog->repair();
    ASSERT_FALSE(repair.alternatives.empty()) << repair.summary();
    EXPECT_EQ(dialog->alternativeList()->count(), static_cast<int>(repair.alternatives.size()));
    EXPECT_EQ(dialog->chosenAlternative(), 0);
    EXPECT_TRUE(dialog->detailsText().contains("Changes:")) << dialog->detailsText().toStdString();
    EXPECT_TRUE(dialog->detailsText().contains("closes at a mean fold"));
    // The preview shows the alternative's closed state: its N copies, its own vertices.
    const RepairAlternative chosen = repair.alternatives.front();  // the dialog closes on Apply
    EXPECT_EQ(dialog->preview()->shownCopyCount(), chosen.project.pattern.segmentCount);
    if (const char* folder = std::getenv("ROTAFOLD_SCREENSHOT_DIR")) {
        QTest::qWait(300);
        dialog->grab().save(QDir(folder).filePath("make-it-fold.png"));  // the guide's picture
    }
    // Apply: the pattern and the key frames in one undo step; undo restores the design.
    dialog->applyButton()->click();
    QTest::qWait(20);
    EXPECT_EQ(document.project().pattern, chosen.project.pattern);
    EXPECT_EQ(document.project().keyFrames, chosen.project.keyFrames);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_TRUE(document.undoStack()->undoText().startsWith("Make it fold"));
    document.undoStack()->undo();
    EXPECT_EQ(document.project(), design);
    document.undoStack()->redo();
    EXPECT_EQ(document.project().pattern, chosen.project.pattern);
    // The dialog (and its preview's render window) is gone while the application still runs.
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
    EXPECT_EQ(window->findChild<RepairDialog*>(), nullptr);
}

TEST_F(WorkbenchTest, CancellingMakeItFoldChangesNothing) {
    const Project design = makeDesignCorpus(DesignCorpusOptions{})[19].project;
    document.setProject(design, QString());
    ASSERT_TRUE(document.waitForMotionEvaluation());
    ASSERT_TRUE(window->makeItFold(RepairOptions{}));
    QTest::qWait(300);
    EXPECT_TRUE(window->backgroundTask()->running());
    window->backgroundTask()->cancel();
    ASSERT_TRUE(window->backgroundTask()->wait(60000));
    QTest::qWait(20);
    EXPECT_EQ(window->findChild<RepairDialog*>(), nullptr);
    EXPECT_TRUE(window->statusBar()->currentMessage().contains("cancelled"))
        << window->statusBar()->currentMessage().toStdString();
    EXPECT_EQ(document.project(), design);
    EXPECT_EQ(document.undoStack()->count(), 0);
}

// Generate Motion's note on a design whose final state does not close says so and offers Make
// It Fold…, which asks for its options and starts the search.
TEST_F(WorkbenchTest, TheNoteOfADesignThatCannotCloseOffersMakeItFold) {
    const Project design = makeDesignCorpus(DesignCorpusOptions{})[19].project;
    document.setProject(design, QString());
    ASSERT_TRUE(document.waitForMotionEvaluation());
    MotionGeneration open;  // as generateMotion reports such a design
    open.project = design;
    open.stop = MotionGenerationStop::FinalStateOpen;
    open.misses.push_back({119, "gap", 2.4, 8.5, 0.0});
    window->tasks()->showMissesNote(open, MotionGenerationOptions{});
    auto* note = window->findChild<QMessageBox*>("MotionGenerationNote");
    ASSERT_NE(note, nullptr);
    EXPECT_TRUE(note->text().startsWith("No final state of this crease pattern closes"))
        << note->text().toStdString();
    EXPECT_EQ(note->findChild<QPushButton*>("AllowMoreKeyFrames"), nullptr);
    auto* repair = note->findChild<QPushButton*>("MakeItFold");
    ASSERT_NE(repair, nullptr);
    QTimer::singleShot(0, [this] {
        auto* dialog = window->findChild<QDialog*>("RepairOptionsDialog");
        ASSERT_NE(dialog, nullptr);
        dialog->accept();
    });
    repair->click();
    EXPECT_TRUE(window->backgroundTask()->running());
    window->backgroundTask()->cancel();
    ASSERT_TRUE(window->backgroundTask()->wait(60000));
    EXPECT_EQ(document.project(), design);
}

// The bundled sphere's final key frame closes as it is: nothing is searched.
TEST_F(WorkbenchTest, MakeItFoldOnADesignThatClosesSaysSoAndChangesNothing) {
    ASSERT_TRUE(window->newFromExample());
    ASSERT_TRUE(document.waitForMotionEvaluation());
    const Project before = document.project();
    ASSERT_TRUE(window->makeItFold(RepairOptions{}));
    ASSERT_TRUE(window->backgroundTask()->wait(60000));
    QTest::qWait(20);
    auto* note = window->findChild<QMessageBox*>("RepairNotNeededNote");
    ASSERT_NE(note, nullptr);
    EXPECT_TRUE(note->text().contains("already closes")) << note->text().toStdString();
    EXPECT_EQ(document.project(), before);
    EXPECT_EQ(document.undoStack()->count(), 0);
}

TEST_F(WorkbenchTest, TheMakeItFoldOptionsAreRememberedAndTheFoldBandCanBeFreed) {
    RepairOptions options = rememberedRepairOptions();
    EXPECT_FALSE(options.freeFold);
    // Answer the dialog: any fold, the rim may change.
    QTimer::singleShot(0, [this] {
        auto* dialog = window->findChild<QDialog*>("RepairOptionsDialog");
        ASSERT_NE(dialog, nullptr);
        auto* band = dialog->findChild<QDoubleSpinBox*>("RepairFoldBand");
        ASSERT_NE(band, nullptr);
        dialog->findChild<QCheckBox*>("RepairAnyFold")->setChecked(true);
        EXPECT_FALSE(band->isEnabled());
        dialog->findChild<QCheckBox*>("RepairAllowRim")->setChecked(true);
        dialog->accept();
    });
    ASSERT_TRUE(askRepairOptions(window.get(), options));
    EXPECT_TRUE(options.freeFold);
    EXPECT_TRUE(options.allowRim);
    EXPECT_FALSE(options.allowSegmentCount);
    const RepairOptions remembered = rememberedRepairOptions();
    EXPECT_TRUE(remembered.freeFold);
    EXPECT_TRUE(remembered.allowRim);
}

}  // namespace
}  // namespace rotafold::ui
