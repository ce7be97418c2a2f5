// The document model without widgets: files, commands and undo, autosave and recovery, and the
// background evaluation of the motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>

#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <cmath>
#include <random>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/fold_format.h"
#include "rotafold/model/document.h"
#include "rotafold/project_file.h"

namespace rotafold::model {
namespace {

// Signals and timers need an application object; one for the whole test program.
QCoreApplication& application() {
    static int argc = 1;
    static char name[] = "rotafold_model_tests";
    static char* argv[] = {name, nullptr};
    static QCoreApplication app(argc, argv);
    return app;
}

class DocumentTest : public ::testing::Test {
protected:
    void SetUp() override {
        application();
        ASSERT_TRUE(m_scratch.isValid());
        document.setRecoveryDirectory(m_scratch.filePath("recovery"));
    }
    QString scratch(const QString& name) const { return m_scratch.filePath(name); }
    std::string text() const { return serializeProject(document.project()); }

    Document document;

private:
    QTemporaryDir m_scratch;
};

Sampling samplingWith41() {
    Sampling sampling;
    sampling.creaseSamples = 41;
    return sampling;
}

TEST_F(DocumentTest, OpensTheExampleOnTheFinalKeyFrame) {
    QSignalSpy replaced(&document, &Document::projectReplaced);
    QSignalSpy current(&document, &Document::currentFrameChanged);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    EXPECT_EQ(replaced.count(), 1);
    EXPECT_EQ(current.count(), 1);
    EXPECT_EQ(document.frameCount(), 120);
    EXPECT_EQ(document.currentFrame(), 119);
    EXPECT_EQ(document.currentKeyFrame(), document.keyFrameCount() - 1);
    EXPECT_EQ(document.displayName(), "origami-sphere-6-handmade.rfold");
    EXPECT_FALSE(document.isModified());
    EXPECT_NEAR(document.currentEvaluation().gap.mean, 0.0381, 0.0005);  // n = 41
    // The evaluation the views show carries the collisions and both gap definitions.
    EXPECT_FALSE(document.currentEvaluation().collisions.empty());
    EXPECT_GE(document.currentEvaluation().materialGap.mean, document.currentEvaluation().gap.mean);
    document.setCurrentKeyFrame(1);  // the dome
    EXPECT_EQ(current.count(), 2);
    EXPECT_EQ(document.currentFrame(), 60);
    EXPECT_NEAR(document.currentEvaluation().gap.mean, 0.4377, 0.001);
    EXPECT_TRUE(document.currentEvaluation().collisions.empty());
    // An interpolated frame, its pose re-optimised.
    document.setCurrentFrame(90);
    EXPECT_EQ(document.currentKeyFrame(), -1);
    EXPECT_TRUE(document.currentFrameResult().poseOptimization.has_value());
    EXPECT_LE(document.currentEvaluation().gap.mean, 0.5);
    document.setCurrentFrame(700);  // out of range: ignored
    EXPECT_EQ(document.currentFrame(), 90);
}

TEST_F(DocumentTest, OpensAFoldExportAsItsProjectUntitled) {
    const Project example = readProjectFile(ROTAFOLD_HANDMADE_SPHERE_FILE);
    ExportOptions options;
    options.sampling = samplingWith41();
    options.keyFrames = {0, 7};
    QTemporaryDir folder;
    const QString path = folder.filePath("sphere.fold");
    writeTextFileAtomically(path.toStdString(), exportFold(example, options));
    document.open(path);
    EXPECT_EQ(document.project(), example);
    EXPECT_TRUE(document.filePath().isEmpty());  // Save asks for a project file
    EXPECT_FALSE(document.isModified());
    // A FOLD file changed by another program is refused; the open project stays.
    QFile file(path);
    ASSERT_TRUE(file.open(QIODevice::ReadWrite));
    QByteArray bytes = file.readAll();
    bytes.replace("\"frame_unit\":\"mm\"", "\"frame_unit\":\"furlong\"");
    file.seek(0);
    file.write(bytes);
    file.close();
    EXPECT_THROW(document.open(path), FileFormatError);
    EXPECT_EQ(document.project(), example);
}

TEST_F(DocumentTest, ABadFileLeavesTheOpenProjectAlone) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const Project before = document.project();
    QSignalSpy replaced(&document, &Document::projectReplaced);
    EXPECT_THROW(document.open(ROTAFOLD_TEST_DATA_DIR "/bad/unknown-version.rfold"),
                 FileFormatError);
    EXPECT_THROW(document.open(ROTAFOLD_TEST_DATA_DIR "/no-such-file.rfold"), FileFormatError);
    EXPECT_EQ(replaced.count(), 0);
    EXPECT_EQ(document.project(), before);
}

TEST_F(DocumentTest, EveryEditIsAnUndoableCommandThatSaysWhatItDid) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string original = text();
    QSignalSpy changed(&document, &Document::keyFrameChanged);
    QSignalSpy modified(&document, &Document::modifiedChanged);
    const int key = document.project().keyFrameAt(81);
    ASSERT_GE(key, 0);
    document.setFoldAngle(key, 2, 1.8);
    EXPECT_EQ(document.undoStack()->undoText(), "Change fold angle at point 3 of key frame 81");
    EXPECT_EQ(document.project().keyFrames[key].fold.foldAngle[2], 1.8);
    ASSERT_EQ(changed.count(), 1);
    EXPECT_EQ(changed.at(0).at(0).toInt(), key);
    EXPECT_TRUE(document.isModified());
    EXPECT_EQ(modified.count(), 1);

    document.undoStack()->undo();
    EXPECT_EQ(text(), original);
    EXPECT_EQ(changed.count(), 2);
    EXPECT_FALSE(document.isModified());

    document.setTorsion(key, 0, 2e-3);
    EXPECT_EQ(document.undoStack()->undoText(), "Change torsion at point 1 of key frame 81");
    document.setSegmentCount(7);
    EXPECT_EQ(document.undoStack()->undoText(), "Change the number of segments to 7");
    EXPECT_EQ(document.editBuilder().pattern().segmentCount(), 7);
    document.setInterpolation(Interpolation::MonotoneCubic);
    EXPECT_EQ(document.undoStack()->undoText(), "Interpolate with monotone cubics");
    document.moveKeyFrame(key, 85);
    EXPECT_EQ(document.undoStack()->undoText(), "Move key frame 81 to frame 85");
    document.removeKeyFrame(key);
    EXPECT_EQ(document.undoStack()->undoText(), "Remove key frame 85");
    const int added = document.addFrameAsKeyFrame(40);
    EXPECT_EQ(document.undoStack()->undoText(), "Add frame 40 as key frame");
    EXPECT_EQ(document.project().keyFrames[added].frame, 40);
    document.undoStack()->setIndex(0);
    EXPECT_EQ(text(), original);
    EXPECT_EQ(document.editBuilder().pattern().segmentCount(), 6);
}

TEST_F(DocumentTest, ADragIsOneCommandAndADragBackIsNone) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string original = text();
    const double start = document.project().keyFrames[1].fold.foldAngle[0];
    {
        const Document::Gesture gesture(document);
        for (int step = 1; step <= 20; ++step) {
            document.setFoldAngle(1, 0, start + 0.01 * step);
        }
    }
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_DOUBLE_EQ(document.project().keyFrames[1].fold.foldAngle[0], start + 0.2);
    document.undoStack()->undo();
    EXPECT_EQ(text(), original);
    document.undoStack()->redo();
    EXPECT_DOUBLE_EQ(document.project().keyFrames[1].fold.foldAngle[0], start + 0.2);

    // A second drag does not merge into the first; one that returns to its start vanishes.
    {
        const Document::Gesture gesture(document);
        document.setFoldAngle(1, 0, start + 0.3);
        document.setFoldAngle(1, 0, start + 0.2);
    }
    EXPECT_EQ(document.undoStack()->count(), 1);
    // Outside a gesture every edit is its own command.
    document.setFoldAngle(1, 0, start);
    document.setFoldAngle(1, 0, start + 0.1);
    EXPECT_EQ(document.undoStack()->count(), 3);
    // Setting the same value again is not an edit.
    document.setFoldAngle(1, 0, start + 0.1);
    EXPECT_EQ(document.undoStack()->count(), 3);
}

// What a view checks against: the frame's result evaluated here, with no worker involved.
FrameResult evaluatedWithoutWorker(const Project& project, int frame) {
    Document fresh;
    fresh.setBackgroundEvaluation(false);
    fresh.setProject(project, {});
    fresh.setCurrentFrame(frame);
    return fresh.currentFrameResult();
}

void expectSameFrame(const FrameResult& a, const FrameResult& b) {
    EXPECT_EQ(a.state.fold, b.state.fold);
    EXPECT_EQ(a.pose, b.pose);
    EXPECT_EQ(a.evaluation.shape.vertices3d, b.evaluation.shape.vertices3d);
    EXPECT_EQ(a.evaluation.gap.mean, b.evaluation.gap.mean);
    EXPECT_EQ(a.evaluation.collisions.modelPairCount, b.evaluation.collisions.modelPairCount);
}

// Inside a drag the views get the last completed frame at once and the edit's frame from the
// worker later (currentFrameEvaluated): never an older one, and the latest edit's in the end,
// equal to the frame evaluated on the GUI thread.
TEST_F(DocumentTest, ADragsFramesComeFromTheWorkerAndTheLatestEditWins) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    document.setCurrentKeyFrame(1);
    // A view as the widgets are one: it shows the frame when it is current, and otherwise waits
    // for currentFrameEvaluated() (keeping what it shows).
    std::vector<double> shownAngles;
    auto view = [&] {
        const FrameResult& shown = document.shownFrameResult();
        if (document.shownFrameResultCurrent()) {
            shownAngles.push_back(shown.state.fold.foldAngle[0]);
        }
    };
    QObject::connect(&document, &Document::keyFrameChanged, &document, view);
    QObject::connect(&document, &Document::currentFrameEvaluated, &document, view);
    const FrameResult before = document.shownFrameResult();
    const double start = before.state.fold.foldAngle[0];
    QSignalSpy evaluated(&document, &Document::currentFrameEvaluated);
    auto gesture = std::make_optional<Document::Gesture>(document);
    SegmentPose pose = document.project().keyFrames[1].pose;
    pose.translation.x() += 1.0;
    document.setPose(1, pose);
    // Until the worker's frame is in, the views keep the last completed one.
    EXPECT_FALSE(document.shownFrameResultCurrent());
    EXPECT_EQ(document.currentFrameResultIfReady(), nullptr);
    EXPECT_EQ(document.shownFrameResult().pose, before.pose);
    document.waitForCurrentFrame();
    EXPECT_EQ(evaluated.count(), 1);
    EXPECT_TRUE(document.shownFrameResultCurrent());
    EXPECT_EQ(document.currentFrameResultIfReady(), &document.shownFrameResult());
    expectSameFrame(document.shownFrameResult(), evaluatedWithoutWorker(document.project(), 60));

    // A burst of edits: whatever the worker finishes in between, the frame shown at the end is
    // the last edit's, and no frame older than one shown before is ever shown.
    shownAngles.clear();
    double angle = start;
    for (int step = 1; step <= 12; ++step) {
        angle += 0.01;
        document.setFoldAngle(1, 0, angle);
        QCoreApplication::processEvents();
    }
    document.waitForCurrentFrame();
    ASSERT_FALSE(shownAngles.empty());
    EXPECT_DOUBLE_EQ(shownAngles.back(), angle);
    EXPECT_TRUE(std::is_sorted(shownAngles.begin(), shownAngles.end()))
        << "an older frame came after a newer one";
    expectSameFrame(document.shownFrameResult(), evaluatedWithoutWorker(document.project(), 60));

    // currentFrameResult() inside the drag waits for the worker: always the latest edit's.
    angle += 0.01;
    document.setFoldAngle(1, 0, angle);
    EXPECT_DOUBLE_EQ(document.currentFrameResult().state.fold.foldAngle[0], angle);
    expectSameFrame(document.currentFrameResult(), evaluatedWithoutWorker(document.project(), 60));
    document.waitForCurrentFrame();

    // The drag's end leaves the frame up to date and tells the views that skipped a stale one.
    angle += 0.01;
    document.setFoldAngle(1, 0, angle);
    ASSERT_FALSE(document.shownFrameResultCurrent());
    const auto signalsBefore = evaluated.count();
    gesture.reset();
    EXPECT_TRUE(document.shownFrameResultCurrent());
    EXPECT_DOUBLE_EQ(document.shownFrameResult().state.fold.foldAngle[0], angle);
    EXPECT_EQ(evaluated.count(), signalsBefore + 1);
    EXPECT_DOUBLE_EQ(shownAngles.back(), angle);
    // The worker's result of that last edit, still queued, changes nothing after the drag.
    QCoreApplication::processEvents();
    EXPECT_EQ(evaluated.count(), signalsBefore + 1);
    // Outside a drag nothing waits: the frame is evaluated when asked for.
    angle += 0.01;
    document.setFoldAngle(1, 0, angle);
    EXPECT_TRUE(document.shownFrameResultCurrent());
    EXPECT_DOUBLE_EQ(shownAngles.back(), angle);
}

// A crease drag: the pattern changes under the worker; every frame it delivers is the latest
// pattern's, and undoing the drag gives the frame before it back exactly.
TEST_F(DocumentTest, APatternDragsFramesFromTheWorkerMatchTheGuiThreadsAndUndo) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const FrameResult opened = document.shownFrameResult();
    const double start = document.project().pattern.creaseCurvature[0];
    {
        const Document::Gesture gesture(document);
        for (int step = 1; step <= 4; ++step) {
            document.setCreaseCurvature(0, start * (1.0 + 0.02 * step));
            document.waitForCurrentFrame();
            expectSameFrame(document.shownFrameResult(),
                            evaluatedWithoutWorker(document.project(), document.currentFrame()));
        }
    }
    document.undoStack()->undo();
    expectSameFrame(document.shownFrameResult(), opened);
}

TEST_F(DocumentTest, RefusedEditsChangeNothing) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string original = text();
    EXPECT_THROW(document.setFoldAngle(1, 0, 3.2), InvalidInputError);  // beyond 180°
    EXPECT_THROW(document.setFoldAngle(1, 9, 1.0), InvalidInputError);  // no such point
    EXPECT_THROW(document.setFoldAngle(42, 0, 1.0), InvalidInputError);
    EXPECT_THROW(document.setSegmentCount(2), InvalidInputError);
    EXPECT_THROW(document.moveKeyFrame(1, 0), InvalidInputError);      // onto the flat key
    EXPECT_THROW(document.setFrameCount(100), InvalidInputError);      // the last key is at 119
    EXPECT_THROW(document.addFrameAsKeyFrame(60), InvalidInputError);  // a key already
    EXPECT_THROW(document.setCreaseCurvature(0, 0.05), Error);  // the crease leaves the segment
    EXPECT_EQ(document.undoStack()->count(), 0);
    EXPECT_EQ(text(), original);
    EXPECT_FALSE(document.isModified());
}

TEST_F(DocumentTest, AddingAFrameAsKeyFrameKeepsItsShapeAndEvaluatedPose) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    document.setCurrentFrame(90);
    const FrameResult before = document.currentFrameResult();
    QSignalSpy added(&document, &Document::keyFrameAdded);
    const int index = document.addFrameAsKeyFrame(90);
    ASSERT_EQ(added.count(), 1);
    EXPECT_EQ(added.at(0).at(0).toInt(), index);
    const KeyFrame& key = document.project().keyFrames[index];
    EXPECT_EQ(key.fold, before.state.fold);
    EXPECT_EQ(key.pose, before.pose);
    // The frame is now a key: same shape and pose, no re-optimisation.
    EXPECT_EQ(document.currentKeyFrame(), index);
    EXPECT_FALSE(document.currentFrameResult().poseOptimization.has_value());
    EXPECT_NEAR(document.currentEvaluation().gap.mean, before.evaluation.gap.mean, 1e-9);
}

TEST_F(DocumentTest, EditingAnInterpolatedFrameInAGestureIsOneUndoStepWithItsNewKeyFrame) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string opened = text();
    document.setCurrentFrame(64);
    ASSERT_EQ(document.currentKeyFrame(), -1);
    auto gesture = std::make_optional<Document::Gesture>(document);
    const int key = document.editableKeyFrame();
    EXPECT_EQ(document.editableKeyFrame(), key) << "the second edit goes to the same key frame";
    for (int step = 1; step <= 5; ++step) {
        document.setFoldAngle(key, 2, 1.6 + 0.01 * step);
    }
    gesture.reset();
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_EQ(document.undoStack()->undoText(), "Edit frame 64 (made a key frame)");
    EXPECT_DOUBLE_EQ(document.project().keyFrames[key].fold.foldAngle[2], 1.6 + 0.05);
    document.undoStack()->undo();
    EXPECT_EQ(text(), opened);
    document.undoStack()->redo();
    EXPECT_DOUBLE_EQ(document.project().keyFrames[key].fold.foldAngle[2], 1.6 + 0.05);
    // At a key frame nothing is added.
    document.setCurrentFrame(81);
    EXPECT_EQ(document.editableKeyFrame(), document.currentKeyFrame());
    EXPECT_EQ(document.undoStack()->count(), 1);
}

TEST_F(DocumentTest, AGeneratedMotionReplacesTheKeyFramesInOneUndoStep) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string opened = text();
    const Project before = document.project();
    // A generated motion as generateMotion returns it: other keys between flat and final.
    Project generated = before;
    generated.keyFrames = {before.keyFrames.front(), before.keyFrames[2], before.keyFrames.back()};
    generated.keyFrames[1].frame = 50;
    generated.keyFrames[1].name = "frame 50";
    generated.keyFrames.back().fold.torsion[1] += 1e-4;
    generated.keyFrames.back().pose.translation.x() += 0.01;
    ASSERT_TRUE(document.applyGeneratedMotion(generated, "Generate the motion"));
    EXPECT_EQ(document.project().keyFrames, generated.keyFrames);
    EXPECT_TRUE(document.project().motion.optimisePoseEveryFrame);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_EQ(document.undoStack()->undoText(), "Generate the motion");
    document.undoStack()->undo();
    EXPECT_EQ(text(), opened);
    document.undoStack()->redo();
    EXPECT_EQ(document.project().keyFrames, generated.keyFrames);
    // The same motion again pushes nothing; one of another pattern is refused, nothing pushed.
    EXPECT_FALSE(document.applyGeneratedMotion(generated, "again"));
    Project other = generated;
    other.pattern.segmentCount = 5;
    EXPECT_THROW(document.applyGeneratedMotion(other, "other"), InvalidInputError);
    Project empty = generated;
    empty.keyFrames.clear();
    EXPECT_THROW(document.applyGeneratedMotion(empty, "empty"), InvalidInputError);
    EXPECT_EQ(document.undoStack()->count(), 1);
    document.undoStack()->undo();
    EXPECT_EQ(text(), opened);
}

TEST_F(DocumentTest, ARepairedDesignReplacesThePatternAndTheKeyFramesInOneUndoStep) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string opened = text();
    const Project before = document.project();
    ASSERT_GT(before.keyFrames.size(), 2u);
    // A repaired design as repairDesign returns it: a new pattern (several values), the flat key
    // and a closed final state.
    Project repaired = before;
    repaired.pattern.boundaryCurvature *= 0.5;
    repaired.pattern.boundaryLength += 3.0;
    repaired.pattern.creaseStartAngle += 0.002;
    repaired.keyFrames = {before.keyFrames.front(), before.keyFrames.back()};
    repaired.keyFrames.back().fold.foldAngle[2] += 0.01;
    repaired.keyFrames.back().pose.translation.z() += 0.5;
    ASSERT_TRUE(document.applyRepairedDesign(repaired, "Make it fold"));
    EXPECT_EQ(document.project().pattern, repaired.pattern);
    EXPECT_EQ(document.project().keyFrames, repaired.keyFrames);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_EQ(document.undoStack()->undoText(), "Make it fold");
    // Its frames are the new pattern's.
    document.setCurrentFrame(before.motion.frameCount - 1);
    EXPECT_TRUE(document.editBuilder().builtFor(repaired.pattern, repaired.editSampling));
    document.undoStack()->undo();
    EXPECT_EQ(text(), opened);
    EXPECT_TRUE(document.editBuilder().builtFor(before.pattern, before.editSampling));
    document.undoStack()->redo();
    EXPECT_EQ(document.project().pattern, repaired.pattern);
    EXPECT_EQ(document.project().keyFrames, repaired.keyFrames);
    // The same design again pushes nothing; one that cannot be built, or of another frame
    // count, is refused with nothing pushed.
    EXPECT_FALSE(document.applyRepairedDesign(repaired, "again"));
    Project unbuildable = repaired;
    unbuildable.pattern.creaseStartAngle = 1.4;  // the crease leaves through a boundary crease
    EXPECT_THROW(document.applyRepairedDesign(unbuildable, "bad"), Error);
    Project frames = repaired;
    frames.motion.frameCount += 1;
    EXPECT_THROW(document.applyRepairedDesign(frames, "frames"), InvalidInputError);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_EQ(document.project().pattern, repaired.pattern);
    document.undoStack()->undo();
    EXPECT_EQ(text(), opened);
}

TEST_F(DocumentTest, AnOptimisedShapeIsOneUndoStep) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string opened = text();
    document.setCurrentFrame(64);
    const FrameResult& frame = document.currentFrameResult();
    ShapeOptimizerOptions options;
    options.maxEvaluations = 120;
    const ShapeOptimization result =
        optimiseShape(document.editBuilder(), frame.state.fold, frame.pose, options);
    ASSERT_LT(result.gapAfter, result.gapBefore);
    // At an interpolated frame: a new key frame with the optimised shape and pose, one step.
    const int keys = document.keyFrameCount();
    ASSERT_TRUE(document.applyOptimisedShape(64, result));
    EXPECT_EQ(document.keyFrameCount(), keys + 1);
    const int key = document.project().keyFrameAt(64);
    ASSERT_GE(key, 0);
    EXPECT_EQ(document.project().keyFrames[key].fold, result.fold);
    EXPECT_EQ(document.undoStack()->count(), 1);
    EXPECT_TRUE(document.undoStack()->undoText().startsWith("Optimise the shape of frame 64"));
    EXPECT_NEAR(document.currentEvaluation().gap.mean, result.gapAfter, 1e-9);
    // At a key frame: its shape and pose change, one step.
    ShapeOptimization second = result;
    second.fold.torsion[0] += 1e-4;
    ASSERT_TRUE(document.applyOptimisedShape(64, second));
    EXPECT_EQ(document.keyFrameCount(), keys + 1);
    EXPECT_EQ(document.project().keyFrames[key].fold, second.fold);
    EXPECT_EQ(document.undoStack()->count(), 2);
    // No improvement: nothing pushed. A result that does not fit is refused.
    ShapeOptimization none = result;
    none.gapAfter = none.gapBefore;
    EXPECT_FALSE(document.applyOptimisedShape(30, none));
    ShapeOptimization broken = result;
    broken.fold.foldAngle[0] = std::nan("");
    EXPECT_THROW(document.applyOptimisedShape(30, broken), InvalidInputError);
    EXPECT_EQ(document.undoStack()->count(), 2);
    while (document.undoStack()->canUndo()) {
        document.undoStack()->undo();
    }
    EXPECT_EQ(text(), opened);
}

TEST_F(DocumentTest, OptimisingPosesIsUndoable) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string opened = text();
    const int dome = document.project().keyFrameAt(60);
    SegmentPose pose = document.project().keyFrames[dome].pose;
    pose.translation.y() += 2.0;
    document.setPose(dome, pose);
    const PoseOptimization result = document.optimisePose(dome);
    EXPECT_GT(result.gapBefore, result.gapAfter + 0.1);
    EXPECT_EQ(document.project().keyFrames[dome].pose, result.pose);
    EXPECT_TRUE(document.undoStack()->undoText().startsWith("Optimise the pose of key frame 60"));
    EXPECT_EQ(document.undoStack()->count(), 2);
    // Optimising again changes nothing and pushes nothing.
    document.optimisePose(dome);
    EXPECT_LE(document.undoStack()->count(), 3);
    while (document.undoStack()->canUndo()) {
        document.undoStack()->undo();
    }
    EXPECT_EQ(text(), opened);

    // All key frames at once: one step that also switches on the per-frame pose optimisation.
    document.setOptimisePoseEveryFrame(false);
    document.setPose(dome, pose);
    const int before = document.undoStack()->count();
    document.applyOptimisedPoses(
        optimiseKeyFramePoses(document.project(), document.project().editSampling));
    EXPECT_EQ(document.undoStack()->count(), before + 1);
    EXPECT_EQ(document.undoStack()->undoText(), "Optimise the pose in all frames");
    EXPECT_TRUE(document.project().motion.optimisePoseEveryFrame);
    EXPECT_FALSE(document.project().keyFrames[dome].pose == pose);
    EXPECT_THROW(document.applyOptimisedPoses({}), InvalidInputError);
    document.undoStack()->undo();
    EXPECT_EQ(document.project().keyFrames[dome].pose, pose);
    EXPECT_FALSE(document.project().motion.optimisePoseEveryFrame);
}

TEST_F(DocumentTest, ThePaperThicknessDecidesWhatCollidesAndIsUndoable) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    const std::string opened = text();
    ASSERT_EQ(document.project().motion.paperThickness, 0.1);
    const double depth = document.currentEvaluation().collisions.maxDepth;  // the closed state
    ASSERT_GT(depth, 0.1);
    document.setPaperThickness(depth + 0.01);  // thicker than the deepest crossing
    EXPECT_TRUE(document.currentEvaluation().collisions.empty());
    EXPECT_TRUE(document.undoStack()->undoText().startsWith("Set the paper thickness to"));
    EXPECT_TRUE(document.isModified());
    document.undoStack()->undo();
    EXPECT_EQ(text(), opened);
    EXPECT_NEAR(document.currentEvaluation().collisions.maxDepth, depth, 1e-12);
    document.undoStack()->redo();
    EXPECT_EQ(document.project().motion.paperThickness, depth + 0.01);
    // Nonsense is refused and leaves no trace.
    const int steps = document.undoStack()->count();
    EXPECT_THROW(document.setPaperThickness(-0.1), InvalidInputError);
    EXPECT_THROW(document.setPaperThickness(std::nan("")), InvalidInputError);
    EXPECT_THROW(document.setPaperThickness(kMaxPaperThickness + 1.0), InvalidInputError);
    EXPECT_EQ(document.undoStack()->count(), steps);
}

TEST_F(DocumentTest, TheEditingSamplingIsAnUndoableEditAndRefusesNonsense) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    document.setEditCreaseSamples(81);
    EXPECT_EQ(document.project().editSampling.creaseSamples, 81);
    EXPECT_EQ(document.currentEvaluation().shape.creaseSampleCount, 81);
    EXPECT_THROW(document.setEditCreaseSamples(2), InvalidInputError);
    EXPECT_EQ(document.undoStack()->count(), 1);
    document.undoStack()->undo();
    EXPECT_EQ(document.currentEvaluation().shape.creaseSampleCount, 41);
}

// The property: 10 000 random edit sequences, undone completely, give the starting
// project byte for byte; redone completely, the final one. The sanitizer build, which looks for
// memory errors rather than for another sequence, runs the first 2 000 (1.5 minutes for all).
TEST_F(DocumentTest, RandomEditSequencesUndoAndRedoToIdenticalBytes) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    std::mt19937 random(20261212);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto pick = [&](int count) { return static_cast<int>(random() % std::max(1, count)); };
    int applied = 0, refused = 0;
    QUndoStack& stack = *document.undoStack();
    const int sequences = test::kSanitizedBuild ? 2000 : 10000;
    for (int sequence = 0; sequence < sequences; ++sequence) {
        const std::string startText = text();
        const int startIndex = stack.index();
        const int length = 1 + pick(6);
        const bool gesture = pick(4) == 0;
        std::optional<Document::Gesture> drag;
        if (gesture) {
            drag.emplace(document);
        }
        for (int e = 0; e < length; ++e) {
            const int keys = document.keyFrameCount();
            const int key = pick(keys);
            try {
                switch (pick(26)) {
                    case 0:
                        document.setFoldAngle(key, pick(5), (unit(random) - 0.5) * 6.0);
                        break;
                    case 1:
                        document.setTorsion(key, pick(5), (unit(random) - 0.5) * 0.02);
                        break;
                    case 2: {
                        SegmentPose pose = document.project().keyFrames[key].pose;
                        pose.rotation = Eigen::Quaterniond(unit(random), unit(random) - 0.5,
                                                           unit(random) - 0.5, unit(random) - 0.5);
                        pose.translation.x() += unit(random) - 0.5;
                        document.setPose(key, pose);
                        break;
                    }
                    case 3:
                        document.setSegmentCount(3 + pick(10));
                        break;
                    case 4:
                        document.setBoundaryCurvature((unit(random) - 0.5) * 0.004);
                        break;
                    case 5:
                        document.setCreaseCurvature(0, 0.002 + unit(random) * 0.001);
                        break;
                    case 6:
                        document.setInterpolation(pick(2) ? Interpolation::Linear
                                                          : Interpolation::MonotoneCubic);
                        break;
                    case 7:
                        document.setFrameCount(120 + pick(60));
                        break;
                    case 8: {
                        KeyFrame added = document.project().keyFrames[key];
                        added.frame = pick(document.frameCount());
                        added.name = "random";
                        document.addKeyFrame(added);
                        break;
                    }
                    case 9:
                        document.removeKeyFrame(key);
                        break;
                    case 10:
                        document.moveKeyFrame(key, pick(document.frameCount()));
                        break;
                    case 11:
                        document.renameKeyFrame(key, QString("key %1").arg(pick(100)));
                        break;
                    case 12:  // evaluates a frame: rarer, to keep the test quick
                        if (pick(8) == 0) {
                            document.addFrameAsKeyFrame(pick(document.frameCount()));
                        } else {
                            document.renameKeyFrame(key, "");
                        }
                        break;
                    case 13:
                        if (pick(2) == 0) {
                            document.setOptimisePoseEveryFrame(pick(2) == 0);
                        } else {  // a negative thickness is refused
                            document.setPaperThickness(0.05 * (pick(12) - 2));
                        }
                        break;
                    case 14:
                        document.setEditCreaseSamples(pick(3) == 0 ? 2 : 31 + 10 * pick(4));
                        break;
                    case 15:  // an edit of the shown frame: it may become a key frame first
                        document.setCurrentFrame(pick(document.frameCount()));
                        if (pick(8) == 0 || document.currentKeyFrame() >= 0) {
                            document.setFoldAngle(document.editableKeyFrame(), pick(5),
                                                  (unit(random) - 0.5) * 6.0);
                        }
                        break;
                    default:  // the common edits of a session: the fold of a key frame
                        if (pick(2) == 0) {
                            document.setFoldAngle(key, pick(5), (unit(random) - 0.5) * 6.0);
                        } else {
                            document.setTorsion(key, pick(5), (unit(random) - 0.5) * 0.02);
                        }
                        break;
                }
                ++applied;
            } catch (const Error&) {
                ++refused;  // refused edits must leave no trace either
            }
        }
        drag.reset();
        const std::string endText = text();
        const int endIndex = stack.index();
        stack.setIndex(startIndex);
        ASSERT_EQ(text(), startText) << "sequence " << sequence << " did not undo";
        stack.setIndex(endIndex);
        ASSERT_EQ(text(), endText) << "sequence " << sequence << " did not redo";
    }
    EXPECT_GT(applied, 2 * sequences);  // most edits apply, some are refused
    EXPECT_GT(refused, sequences / 100);
    // All the way back to the file as opened.
    stack.setIndex(0);
    EXPECT_EQ(text(), serializeProject(readProjectFile(ROTAFOLD_HANDMADE_SPHERE_FILE)));
}

TEST_F(DocumentTest, SaveAsWritesTheProjectAndMarksItClean) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    document.setTorsion(1, 0, 3e-3);
    QSignalSpy path(&document, &Document::filePathChanged);
    document.saveAs(scratch("saved.rfold"));
    EXPECT_FALSE(document.isModified());
    EXPECT_EQ(path.count(), 1);
    EXPECT_EQ(document.displayName(), "saved.rfold");
    EXPECT_EQ(readProjectFile(scratch("saved.rfold").toStdString()), document.project());
    document.setTorsion(1, 0, 2e-3);
    document.save();
    EXPECT_EQ(readProjectFile(scratch("saved.rfold").toStdString()), document.project());
    // A save that cannot be written keeps the project modified.
    document.setTorsion(1, 0, 1e-3);
    EXPECT_THROW(document.saveAs(scratch("no/such/folder/x.rfold")), Error);
    EXPECT_TRUE(document.isModified());
}

TEST_F(DocumentTest, AutosaveLeavesARecoveryFileThatIsFoundAndRestoredAfterACrash) {
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    document.setAutosaveInterval(60);
    document.autosaveNow();  // unmodified: nothing to save
    EXPECT_FALSE(QFile::exists(document.recoveryFilePath()));
    document.setFoldAngle(2, 1, 1.7);
    document.autosaveNow();
    const QString recovery = document.recoveryFilePath();
    ASSERT_TRUE(QFile::exists(recovery));
    EXPECT_EQ(readProjectFile(recovery.toStdString()), document.project());
    // A running session's file is not offered.
    EXPECT_TRUE(Document::findRecoveryFiles(document.recoveryDirectory()).empty());

    // Simulate the crash: the same files, written by a process that has gone (no pid is that
    // large: Linux's pid_max is at most 2^22).
    const QString crashed = document.recoveryDirectory() + "/crashed.rfold";
    ASSERT_TRUE(QFile::copy(recovery, crashed));
    QFile sidecar(recovery + ".json");
    ASSERT_TRUE(sidecar.open(QIODevice::ReadOnly));
    QJsonObject meta = QJsonDocument::fromJson(sidecar.readAll()).object();
    meta["pid"] = 2147480000.0;
    QFile copy(crashed + ".json");
    ASSERT_TRUE(copy.open(QIODevice::WriteOnly));
    copy.write(QJsonDocument(meta).toJson());
    copy.close();

    const std::vector<RecoveryFile> found =
        Document::findRecoveryFiles(document.recoveryDirectory());
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].originalPath, document.filePath());
    EXPECT_TRUE(found[0].savedAt.isValid());
    Document restored;
    restored.setBackgroundEvaluation(false);
    restored.setRecoveryDirectory(document.recoveryDirectory());
    restored.restore(found[0]);
    EXPECT_EQ(restored.project(), document.project());
    EXPECT_EQ(restored.filePath(), document.filePath());
    EXPECT_TRUE(restored.isModified());
    EXPECT_FALSE(QFile::exists(crashed));

    // Saving (here: to another file) removes the session's own recovery file.
    document.saveAs(scratch("after.rfold"));
    EXPECT_FALSE(QFile::exists(recovery));
}

TEST_F(DocumentTest, TheAutosaveTimerWritesTheRecoveryFile) {
    document.setBackgroundEvaluation(false);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    document.setAutosaveInterval(1);
    EXPECT_EQ(document.autosaveInterval(), 1);
    document.setTorsion(1, 4, 3e-3);
    const QString recovery = document.recoveryFilePath();
    EXPECT_FALSE(QFile::exists(recovery));
    QDeadlineTimer deadline(5000);
    while (!QFile::exists(recovery) && !deadline.hasExpired()) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
    }
    ASSERT_TRUE(QFile::exists(recovery)) << "no autosave within 5 s at a 1 s interval";
    EXPECT_EQ(readProjectFile(recovery.toStdString()), document.project());
    document.setAutosaveInterval(0);              // off
    document.saveAs(scratch("autosaved.rfold"));  // a save removes it
    EXPECT_FALSE(QFile::exists(recovery));
}

TEST_F(DocumentTest, TheMotionIsEvaluatedInTheBackgroundAfterEveryEdit) {
    QSignalSpy ready(&document, &Document::motionEvaluationReady);
    QSignalSpy progress(&document, &Document::motionEvaluationProgress);
    document.open(ROTAFOLD_HANDMADE_SPHERE_FILE);
    ASSERT_TRUE(document.waitForMotionEvaluation());
    EXPECT_EQ(document.motionFrames().size(), 120u);
    EXPECT_GE(ready.count(), 1);
    QCoreApplication::processEvents();
    EXPECT_GT(progress.count(), 0);
    for (const FrameResult& frame : document.motionFrames()) {
        EXPECT_LE(frame.evaluation.gap.mean, 0.5);
    }
    // Edits while it runs: the last one wins, the views never see a stale "current" result.
    for (int step = 0; step < 5; ++step) {
        document.setTorsion(3, 2, 2e-3 + step * 1e-4);
    }
    EXPECT_FALSE(document.motionEvaluationCurrent());
    ASSERT_TRUE(document.waitForMotionEvaluation());
    EXPECT_TRUE(document.motionEvaluationCurrent());
    const int frame = 85;
    document.setCurrentFrame(frame);
    EXPECT_EQ(document.currentEvaluation().gap.mean,
              document.motionFrames()[frame].evaluation.gap.mean);
}

}  // namespace
}  // namespace rotafold::model
