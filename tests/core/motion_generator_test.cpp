// Whole-motion generation from the flat and final key frames: what it guarantees on every run
// (a valid, editable project, the key-frame limit, no worse than the start, cancel, nothing
// added when nothing is needed). How close it gets is reported by `rotafold-cli optimize-motion`.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

Project example() {
    return readProjectFile(test::examplePath("origami-sphere-6.rfold"));
}

double worstMeanGap(const Project& project) {
    MotionEvaluator evaluator;
    MotionEvaluationOptions options;
    options.sampling = project.exportSampling;  // as the generator judges the frames
    options.measureCollisions = false;
    evaluator.evaluate(project, options);
    double worst = 0.0;
    for (const FrameResult& frame : evaluator.frames()) {
        worst = std::max(worst, frame.evaluation.gap.mean);
    }
    return worst;
}

TEST(MotionGenerator, AddsOptimisedKeyFramesWithinTheLimitAndImprovesTheMotion) {
    const Project project = example();
    Project flatAndFinal = project;
    flatAndFinal.keyFrames = {project.keyFrames.front(), project.keyFrames.back()};
    const double before = worstMeanGap(flatAndFinal);
    MotionGenerationOptions options;
    options.maxKeyFrames = 4;
    options.shape.maxEvaluations = 150;
    options.optimiseFinal = false;
    std::vector<std::string> stages;
    const MotionGeneration result = generateMotion(
        project, options, nullptr, [&](const std::string& s) { stages.push_back(s); });
    EXPECT_NO_THROW(result.project.validate());
    ASSERT_LE(result.project.keyFrames.size(), 4u);
    EXPECT_EQ(result.project.keyFrames.front(), project.keyFrames.front());
    EXPECT_EQ(result.project.keyFrames.back(), project.keyFrames.back());
    EXPECT_EQ(result.steps.size() - result.removedKeyFrames.size() + 2,
              result.project.keyFrames.size());
    EXPECT_FALSE(stages.empty());
    EXPECT_TRUE(result.project.motion.optimisePoseEveryFrame);
    // The interpolated flat → final motion is far off; two optimised keys bring it down (this
    // short run fixes collisions first; the full run is reported by the CLI).
    EXPECT_GT(before, 1.0);
    EXPECT_LT(result.worstMeanGap, 0.9 * before) << result.summary();
    EXPECT_NEAR(worstMeanGap(result.project), result.worstMeanGap, 1e-9);
    for (const MotionGenerationStep& step : result.steps) {
        const bool kept = result.project.keyFrameAt(step.frame) >= 0;
        const bool removed = std::count(result.removedKeyFrames.begin(),
                                        result.removedKeyFrames.end(), step.frame) > 0;
        EXPECT_TRUE(kept || removed) << step.frame;
    }
    // A normal project: it saves and reads back equal.
    EXPECT_EQ(parseProject(serializeProject(result.project)), result.project);
}

TEST(MotionGenerator, AddsNothingWhenEveryFrameIsWithinTolerance) {
    MotionGenerationOptions options;
    options.meanGapTolerance = 100.0;
    options.maxGapTolerance = 100.0;
    options.contactTolerance = 10.0;
    options.optimiseFinal = false;
    const Project project = example();
    const MotionGeneration result = generateMotion(project, options);
    EXPECT_EQ(result.stop, MotionGenerationStop::WithinTolerance) << result.summary();
    ASSERT_EQ(result.project.keyFrames.size(), 2u);
    EXPECT_TRUE(result.steps.empty());
}

TEST(MotionGenerator, ACancelledRunReturnsAValidProject) {
    std::atomic<bool> cancel{true};
    MotionGenerationOptions options;
    const MotionGeneration result = generateMotion(example(), options, &cancel);
    EXPECT_EQ(result.stop, MotionGenerationStop::Cancelled);
    EXPECT_NO_THROW(result.project.validate());
}

TEST(MotionGenerator, RefusesBadOptions) {
    MotionGenerationOptions options;
    options.meanGapTolerance = 0.0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.maxKeyFrames = 1;
    EXPECT_THROW(options.validate(), InvalidInputError);
    Project single = example();
    single.keyFrames.resize(1);
    EXPECT_THROW(generateMotion(single, {}), InvalidInputError);
}

}  // namespace
}  // namespace rotafold
