// MATH.md §7 test 14 and the appendix: the linear flat → dome → closed reference motion has valid
// rulings in every frame and its re-optimised gaps match the table; per-parameter PCHIP in time
// makes the first in-between frames cross (§6.3), so monotone cubic falls back to linear there.
#include <gtest/gtest.h>

#include "core/test_support.h"
#include "rotafold/metrics.h"
#include "rotafold/motion.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

// The reference project of §5.7 (format version 1: keys at t = 0, 0.5, 1, i.e. frames 0, 20 and
// 40 of a 41-frame motion), at the appendix's sampling.
const Project& reference() {
    static const Project project =
        readProjectFile(test::dataPath("reference/reference-motion-v1.rfold"));
    return project;
}

MotionEvaluationOptions appendixOptions(bool optimisePose) {
    MotionEvaluationOptions options;
    options.sampling = test::samplingWith(81);
    options.optimisePose = optimisePose;
    options.measureCollisions = false;
    return options;
}

// The appendix table: t, gap with the interpolated pose, gap with the pose re-optimised.
struct AppendixRow {
    double t, gapInterpolated, gapReoptimised;
};
constexpr AppendixRow kAppendix[] = {
    {0.00, 0.000, 0.000},  {0.05, 0.158, 0.028},  {0.10, 0.262, 0.049},  {0.15, 0.319, 0.071},
    {0.20, 0.345, 0.096},  {0.25, 0.363, 0.125},  {0.30, 0.400, 0.161},  {0.35, 0.456, 0.206},
    {0.40, 0.494, 0.263},  {0.45, 0.472, 0.338},  {0.50, 0.438, 0.438},  {0.55, 13.849, 0.647},
    {0.60, 25.156, 1.103}, {0.65, 33.270, 1.753}, {0.70, 38.063, 2.461}, {0.75, 39.524, 0.666},
    {0.80, 37.713, 0.653}, {0.85, 32.719, 0.592}, {0.90, 24.639, 0.467}, {0.95, 13.637, 0.270},
    {1.00, 0.038, 0.038},
};

TEST(ReferenceMotion, VersionOneKeysBecomeFramesOfA41FrameMotion) {
    ASSERT_EQ(reference().motion.frameCount, 41);
    ASSERT_EQ(reference().keyFrames.size(), 3u);
    EXPECT_EQ(reference().keyFrames[0].frame, 0);
    EXPECT_EQ(reference().keyFrames[1].frame, 20);
    EXPECT_EQ(reference().keyFrames[2].frame, 40);
    EXPECT_EQ(reference().motion.interpolation, Interpolation::Linear);
}

TEST(ReferenceMotion, LinearFramesAreValidAndReoptimisedGapsMatchTheAppendix) {
    // The prototype re-optimised from the interpolated pose only; so does this test.
    MotionEvaluationOptions options = appendixOptions(true);
    options.pose.tryAllStarts = false;
    MotionEvaluator evaluator;
    const MotionEvaluationReport report = evaluator.evaluate(reference(), options);
    ASSERT_FALSE(report.cancelled);
    ASSERT_EQ(evaluator.frames().size(), 41u);
    for (int f = 0; f < 41; ++f) {
        const FrameResult& frame = evaluator.frames()[f];
        EXPECT_EQ(frame.evaluation.metrics.rulingCrossingCount(), 0) << "frame " << f;
        EXPECT_TRUE(frame.valid()) << "frame " << f;
    }
    for (int row = 0; row < 21; ++row) {
        const FrameResult& frame = evaluator.frames()[2 * row];
        const double expected = kAppendix[row].gapReoptimised;
        EXPECT_NEAR(frame.evaluation.gap.mean, expected, std::max(0.02 * expected, 1e-3))
            << "t = " << kAppendix[row].t;
    }
}

TEST(ReferenceMotion, TryingEveryStartNeverDoesWorseThanTheAppendix) {
    // Rotafold's default also starts from the identity and the screw axis (§5.5): frames near
    // t = 0.70 then reach the closed branch, 0.65 mm where the prototype stayed at 2.46 mm.
    MotionEvaluator evaluator;
    evaluator.evaluate(reference(), appendixOptions(true));
    for (int row = 0; row < 21; ++row) {
        const double expected = kAppendix[row].gapReoptimised;
        EXPECT_LE(evaluator.frames()[2 * row].evaluation.gap.mean,
                  expected + std::max(0.02 * expected, 1e-3))
            << "t = " << kAppendix[row].t;
    }
    EXPECT_LT(evaluator.frames()[28].evaluation.gap.mean, 0.7);  // t = 0.70
}

TEST(ReferenceMotion, InterpolatedPoseGapsMatchTheAppendix) {
    MotionEvaluator evaluator;
    evaluator.evaluate(reference(), appendixOptions(false));
    for (int row = 0; row < 21; ++row) {
        const FrameResult& frame = evaluator.frames()[2 * row];
        EXPECT_FALSE(frame.poseOptimization.has_value());
        const double expected = kAppendix[row].gapInterpolated;
        EXPECT_NEAR(frame.evaluation.gap.mean, expected, std::max(0.02 * expected, 1e-3))
            << "t = " << kAppendix[row].t;
    }
}

TEST(ReferenceMotion, PchipInTimeMakesTheFirstFramesInvalid) {
    const SegmentBuilder builder = test::builderFor(reference().pattern, 81);
    std::vector<SegmentPose> poses;
    for (const KeyFrame& key : reference().keyFrames) {
        poses.push_back(key.pose);
    }
    const MotionInterpolator interpolator(reference(), poses);
    for (int frame : {2, 4}) {  // t = 0.05, 0.10
        const FrameState state = interpolator.frame(frame, Interpolation::MonotoneCubic);
        const SegmentMetrics metrics = measureSegment(builder.build(state.fold));
        EXPECT_FALSE(metrics.valid()) << "frame " << frame;
        EXPECT_GT(metrics.rulingCrossingCount(), 0) << "frame " << frame;
    }
}

TEST(ReferenceMotion, MonotoneCubicFallsBackToLinearWhereAFrameIsInvalid) {
    Project project = reference();
    project.motion.interpolation = Interpolation::MonotoneCubic;
    MotionEvaluator evaluator;
    const MotionEvaluationReport report = evaluator.evaluate(project, appendixOptions(false));
    EXPECT_GE(report.rejectedIntervals, 1);
    EXPECT_EQ(report.framesChecked, 38);  // every in-between frame
    for (int f = 0; f < 41; ++f) {
        const FrameResult& frame = evaluator.frames()[f];
        EXPECT_TRUE(frame.valid()) << "frame " << f;
        if (f > 0 && f < 20) {  // flat → dome crosses with PCHIP: the interval is linear
            EXPECT_TRUE(frame.cubicRejected) << "frame " << f;
            EXPECT_EQ(frame.state.interpolation, Interpolation::Linear);
        }
    }
}

}  // namespace
}  // namespace rotafold
