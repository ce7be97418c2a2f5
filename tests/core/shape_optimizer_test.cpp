// Shape optimisation of one frame: the gap closes while the constraints hold (at the
// verification sampling), bounds, mean fold, smoothness, target, cancel and the flat state.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <numbers>

#include "core/test_support.h"
#include "rotafold/collision.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics.h"
#include "rotafold/motion.h"
#include "rotafold/project_file.h"
#include "rotafold/shape_optimizer.h"

namespace rotafold {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Frame 64 of the bundled sphere, interpolated between the dome (60) and frame 70: its pose
// re-optimised, the worst frame of the hand-made motion (0.45 mm).
class ShapeOptimizerTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        project = new Project(readProjectFile(test::handMadeSpherePath()));
        search = new SegmentBuilder(makeBuilder(*project, test::samplingWith(41)));
        verification = new SegmentBuilder(makeBuilder(*project, test::samplingWith(81)));
        MotionEvaluator evaluator;
        MotionEvaluationOptions options;
        options.sampling = test::samplingWith(41);
        options.measureCollisions = false;
        options.onlyFrames = {64};
        evaluator.evaluate(*project, options);
        frame = new FrameResult(evaluator.frames()[64]);
    }
    static void TearDownTestSuite() {
        delete frame;
        delete verification;
        delete search;
        delete project;
    }
    static ShapeOptimizerOptions quick() {
        ShapeOptimizerOptions options;
        options.maxEvaluations = 300;
        return options;
    }
    // Frame 64's shape searched from its interpolated state, verified at n = 81.
    static ShapeOptimization optimiseFrame(const ShapeOptimizerOptions& options) {
        return optimiseShape(*search, frame->state.fold, frame->pose, options, nullptr,
                             verification);
    }
    static double mean(const std::vector<double>& values) {
        double sum = 0.0;
        for (double v : values) {
            sum += v;
        }
        return sum / static_cast<double>(values.size());
    }
    static inline Project* project = nullptr;
    static inline SegmentBuilder* search = nullptr;
    static inline SegmentBuilder* verification = nullptr;
    static inline FrameResult* frame = nullptr;
};

TEST_F(ShapeOptimizerTest, ClosesTheGapOfTheWorstFrameWithinItsConstraints) {
    const ShapeOptimizerOptions options = quick();
    const ShapeOptimization result = optimiseFrame(options);
    EXPECT_NEAR(result.gapBefore, 0.452, 0.005);
    EXPECT_LT(result.gapAfter, 0.5 * result.gapBefore) << result.summary();
    EXPECT_LT(result.maxGapAfter, result.maxGapBefore);
    EXPECT_TRUE(result.constraintsMet(options)) << result.summary();
    // The frame stays where it is in the motion: its mean fold angle is held.
    EXPECT_NEAR(result.meanFoldAfter, result.meanFoldBefore, 1e-12);
    EXPECT_NEAR(mean(result.fold.foldAngle), mean(frame->state.fold.foldAngle), 1e-12);
    // The reported status is true at the verification sampling.
    const SegmentShape shape = verification->build(result.fold);
    const SegmentMetrics metrics = measureSegment(shape);
    EXPECT_TRUE(metrics.valid());
    EXPECT_EQ(metrics.rulingCrossingCount(), 0);
    EXPECT_GE(metrics.focal.margin, options.focalMargin);
    EXPECT_TRUE(findCollisions(shape, result.pose, 6).empty());
    EXPECT_LE(result.evaluations, options.maxEvaluations + 1);
    EXPECT_EQ(result.stopReason, ShapeStopReason::EvaluationLimit);
    // Deterministic: the same search gives the same shape.
    const ShapeOptimization again = optimiseFrame(options);
    EXPECT_EQ(again.fold, result.fold);
}

TEST_F(ShapeOptimizerTest, KeepsTheFoldAnglesWithinTheUsersBoundsAndTheProfileSmooth) {
    ShapeOptimizerOptions options = quick();
    options.foldAngleMin = 90.0 * kDeg;
    options.foldAngleMax = 93.0 * kDeg;
    options.torsionBound = 0.004;
    options.smoothnessWeight = 10.0;  // a straight profile costs nothing, a bent one a lot
    const ShapeOptimization result =
        optimiseShape(*search, frame->state.fold, frame->pose, options);
    EXPECT_TRUE(result.foldWithinBounds);
    for (double rho : result.fold.foldAngle) {
        EXPECT_GE(rho, options.foldAngleMin - 1e-12);
        EXPECT_LE(rho, options.foldAngleMax + 1e-12);
    }
    for (double tau : result.fold.torsion) {
        EXPECT_LE(std::abs(tau), options.torsionBound + 1e-12);
    }
    auto bending = [](const std::vector<double>& v, double scale) {
        double sum = 0.0;
        for (std::size_t j = 1; j + 1 < v.size(); ++j) {
            sum += std::pow((v[j - 1] - 2.0 * v[j] + v[j + 1]) * scale, 2);
        }
        return sum;
    };
    // The start is bent (its control values zig-zag); the smooth result much less.
    const double before =
        bending(frame->state.fold.foldAngle, 1.0 / kDeg) + bending(frame->state.fold.torsion, 1e3);
    const double after =
        bending(result.fold.foldAngle, 1.0 / kDeg) + bending(result.fold.torsion, 1e3);
    EXPECT_LT(after, 0.5 * before) << result.summary();
}

TEST_F(ShapeOptimizerTest, StopsAtTheTargetGapOrWhenCancelled) {
    ShapeOptimizerOptions options = quick();
    options.targetGap = 0.3;
    const ShapeOptimization reached =
        optimiseShape(*search, frame->state.fold, frame->pose, options);
    EXPECT_EQ(reached.stopReason, ShapeStopReason::TargetReached) << reached.summary();
    EXPECT_LE(reached.gapAfter, 0.3);
    EXPECT_LT(reached.evaluations, options.maxEvaluations);
    std::atomic<bool> cancel{true};
    const ShapeOptimization cancelled =
        optimiseShape(*search, frame->state.fold, frame->pose, quick(), &cancel);
    EXPECT_EQ(cancelled.stopReason, ShapeStopReason::Cancelled);
    EXPECT_EQ(cancelled.fold, frame->state.fold);
    EXPECT_LE(cancelled.evaluations, 1);
}

TEST_F(ShapeOptimizerTest, TheFlatSheetHasNothingToClose) {
    FoldParameters flat = project->keyFrames.front().fold;
    const ShapeOptimization result = optimiseShape(*search, flat, SegmentPose{}, quick());
    EXPECT_EQ(result.stopReason, ShapeStopReason::NoImprovement);
    EXPECT_EQ(result.fold, flat);
    EXPECT_NEAR(result.gapAfter, 0.0, 1e-9);
    EXPECT_EQ(result.evaluations, 0);
}

TEST_F(ShapeOptimizerTest, RefusesBadOptions) {
    ShapeOptimizerOptions inverted = quick();
    inverted.foldAngleMin = 100.0 * kDeg;
    inverted.foldAngleMax = 90.0 * kDeg;
    EXPECT_THROW(optimiseShape(*search, frame->state.fold, frame->pose, inverted),
                 InvalidInputError);
    ShapeOptimizerOptions negative = quick();
    negative.smoothnessWeight = -1.0;
    EXPECT_THROW(negative.validate(), InvalidInputError);
    ShapeOptimizerOptions torsion = quick();
    torsion.torsionBound = 0.0;
    EXPECT_THROW(torsion.validate(), InvalidInputError);
    ShapeOptimizerOptions limits = quick();
    limits.maxEvaluations = 0;
    EXPECT_THROW(limits.validate(), InvalidInputError);
}

TEST_F(ShapeOptimizerTest, TheGlobalPhaseAndItsLocalSearchesGiveTheSameResultOnOneAndTwoThreads) {
    ShapeOptimizerOptions options = quick();
    options.maxEvaluations = 120;
    options.globalSamples = 8;
    options.localStarts = 2;
    options.threads = 1;
    const ShapeOptimization one = optimiseFrame(options);
    options.threads = 2;
    const ShapeOptimization two = optimiseFrame(options);
    EXPECT_EQ(one.globalSamples, 8);
    EXPECT_EQ(one.localSearches, 2);
    EXPECT_EQ(one.fold, two.fold);
    EXPECT_EQ(one.pose, two.pose);
    EXPECT_EQ(one.gapAfter, two.gapAfter);
    EXPECT_EQ(one.evaluations, two.evaluations);
    EXPECT_EQ(one.winningStart, two.winningStart);
    EXPECT_LT(one.gapAfter, one.gapBefore) << one.summary();
    EXPECT_TRUE(one.constraintsMet(options)) << one.summary();
}

TEST_F(ShapeOptimizerTest, TheLeastSquaresStageClosesMoreWithinTheSameSimplexBudget) {
    ShapeOptimizerOptions options = quick();
    options.maxEvaluations = 150;
    options.leastSquaresIterations = 0;
    const ShapeOptimization simplex = optimiseFrame(options);
    options.leastSquaresIterations = 30;
    const ShapeOptimization both = optimiseFrame(options);
    EXPECT_LT(both.gapAfter, simplex.gapAfter) << simplex.summary() << "\n" << both.summary();
    EXPECT_TRUE(both.constraintsMet(options)) << both.summary();
    EXPECT_NEAR(both.meanFoldAfter, both.meanFoldBefore, 1e-12);  // still held exactly
}

TEST_F(ShapeOptimizerTest, TheMeanFoldMovesNoFurtherThanItsTolerance) {
    ShapeOptimizerOptions options = quick();
    options.meanFoldTolerance = 1.5 * kDeg;
    options.globalSamples = 6;
    options.localStarts = 2;
    const ShapeOptimization result = optimiseFrame(options);
    EXPECT_LE(std::abs(result.meanFoldAfter - result.meanFoldBefore), 1.5 * kDeg + 1e-12);
    EXPECT_NEAR(mean(result.fold.foldAngle), result.meanFoldAfter, 1e-12);
    options.meanFoldTolerance = -1.0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options.meanFoldTolerance = 0.0;
    options.localStarts = 0;
    EXPECT_THROW(options.validate(), InvalidInputError);
}

// Why a seam stays open: on a corpus design whose naive final state (7 segments folded to 117°)
// has boundary creases that meet by a turn twice the 51.4° that closing needs, the search says
// so ("the seam's turn"); on the lamp shade's final state, which closes, it does not.
TEST(ShapeOptimizerSeam, ReportsTheTurnBetweenTheBoundaryCreasesAgainstTheOneClosingNeeds) {
    ShapeOptimizerOptions options;
    options.maxEvaluations = 60;
    options.leastSquaresIterations = 2;
    const Project design = makeDesignCorpus({})[12].project;
    ASSERT_EQ(design.pattern.segmentCount, 7);
    const SegmentBuilder builder = makeBuilder(design, design.editSampling);
    const ShapeOptimization open =
        optimiseShape(builder, design.keyFrames.back().fold, design.keyFrames.back().pose, options);
    EXPECT_NEAR(open.symmetryTurn, 2.0 * std::numbers::pi / 7.0, 1e-12);
    EXPECT_GT(std::abs(open.seam.turn - open.symmetryTurn), 30.0 * kDeg);
    EXPECT_NE(std::find(open.binding.begin(), open.binding.end(), "the seam's turn"),
              open.binding.end())
        << open.summary();
    EXPECT_LE(open.seam.rms, open.materialGapRms + 1e-12);
    EXPECT_NE(open.summary().find("seam bound"), std::string::npos);

    const Project lamp = readProjectFile(test::examplePath("lamp-shade-5.rfold"));
    const SegmentBuilder lampBuilder = makeBuilder(lamp, lamp.editSampling);
    const ShapeOptimization closes =
        optimiseShape(lampBuilder, lamp.keyFrames.back().fold, lamp.keyFrames.back().pose, options);
    EXPECT_NEAR(closes.seam.turn, closes.symmetryTurn, 1.0 * kDeg) << closes.summary();
    EXPECT_EQ(std::find(closes.binding.begin(), closes.binding.end(), "the seam's turn"),
              closes.binding.end())
        << closes.summary();
}

}  // namespace
}  // namespace rotafold
