// Issue 7's acceptance: from each bundled design's flat and final key frames alone, the
// generated motion has, in every frame and at the export sampling (n = 161, K = 100), a mean gap
// ≤ 0.25 mm, a largest gap ≤ 1 mm, no ruling crossing, valid rulings and no collision deeper
// than the paper's thickness (0.1 mm), with at most 8 key frames. Measured again here by an
// evaluation of its own, not taken from the generator's report. Slow (a generation takes 0.5–2
// minutes): its own executable and ctest label, left out of the sanitizer run.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <numbers>
#include <string>

#include "core/test_support.h"
#include "rotafold/evaluation.h"
#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

constexpr double kMeanGapTolerance = 0.25;  // [mm]
constexpr double kMaxGapTolerance = 1.0;    // [mm]
constexpr double kPaperThickness = 0.1;     // contact, not collision, below this depth [mm]
constexpr std::size_t kMaxKeyFrames = 8;

struct Worst {
    double meanGap = 0.0, maxGap = 0.0;
    int crossings = 0, invalid = 0, colliding = 0;
};

Worst measure(const Project& project) {
    MotionEvaluator evaluator;
    MotionEvaluationOptions options;
    options.sampling = project.exportSampling;
    options.contactTolerance = kPaperThickness;
    evaluator.evaluate(project, options);
    Worst worst;
    for (const FrameResult& frame : evaluator.frames()) {
        const FrameEvaluation& e = frame.evaluation;
        worst.meanGap = std::max(worst.meanGap, e.gap.mean);
        worst.maxGap = std::max(worst.maxGap, e.gap.max);
        worst.crossings += e.metrics.rulingCrossingCount();
        worst.invalid += frame.valid() ? 0 : 1;
        worst.colliding += e.collisions.empty() ? 0 : 1;
    }
    return worst;
}

class GeneratedMotion : public ::testing::TestWithParam<const char*> {};

TEST_P(GeneratedMotion, MeetsTheGapRulingAndCollisionTargetsInEveryFrame) {
    const Project design = readProjectFile(test::examplePath(GetParam()));
    Project flatAndFinal = design;
    flatAndFinal.keyFrames = {design.keyFrames.front(), design.keyFrames.back()};
    // The start misses the targets: the generation has work to do.
    const Worst start = measure(flatAndFinal);
    EXPECT_TRUE(start.meanGap > kMeanGapTolerance && start.maxGap > kMaxGapTolerance)
        << start.meanGap << " / " << start.maxGap << " mm";

    MotionGenerationOptions options;  // the defaults are the targets
    ASSERT_DOUBLE_EQ(options.meanGapTolerance, kMeanGapTolerance);
    ASSERT_DOUBLE_EQ(options.maxGapTolerance, kMaxGapTolerance);
    ASSERT_FALSE(options.contactTolerance.has_value());  // the project's paper thickness
    ASSERT_DOUBLE_EQ(design.motion.paperThickness, kPaperThickness);
    ASSERT_EQ(options.maxKeyFrames, static_cast<int>(kMaxKeyFrames));
    const MotionGeneration generated = generateMotion(design, options);
    std::cout << GetParam() << ": " << generated.summary() << '\n';
    EXPECT_EQ(generated.stop, MotionGenerationStop::WithinTolerance) << generated.summary();

    const Project& motion = generated.project;
    ASSERT_GE(motion.keyFrames.size(), 2u);
    EXPECT_LE(motion.keyFrames.size(), kMaxKeyFrames);
    EXPECT_EQ(motion.keyFrames.front(), design.keyFrames.front());  // the flat key as it was
    EXPECT_EQ(motion.keyFrames.back().frame, design.keyFrames.back().frame);
    EXPECT_EQ(motion.pattern, design.pattern);

    const Worst result = measure(motion);
    std::cout << "  measured at n = " << motion.exportSampling.creaseSamples << ": worst mean gap "
              << result.meanGap << " mm (start " << start.meanGap << "), worst max gap "
              << result.maxGap << " mm (start " << start.maxGap << ")\n";
    EXPECT_LE(result.meanGap, kMeanGapTolerance);
    EXPECT_LE(result.maxGap, kMaxGapTolerance);
    EXPECT_EQ(result.crossings, 0);
    EXPECT_EQ(result.invalid, 0);
    EXPECT_EQ(result.colliding, 0);
    // The report agrees with the independent measurement.
    EXPECT_NEAR(generated.worstMeanGap, result.meanGap, 1e-9);

    // A normal project: it survives the file format unchanged.
    EXPECT_EQ(parseProject(serializeProject(motion), "generated"), motion);
}

INSTANTIATE_TEST_SUITE_P(BundledDesigns, GeneratedMotion,
                         ::testing::Values("origami-sphere-6.rfold", "lamp-shade-5.rfold",
                                           "bowl-8.rfold"),
                         [](const ::testing::TestParamInfo<const char*>& design) {
                             std::string name = design.param;
                             name = name.substr(0, name.find('.'));
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

// A designer who guesses the final fold far off: the sphere's final key left naive at 150°
// (constant fold, no torsion, identity pose). Within 3° of it a strongly graded fold with torsion
// closes the seam (the band's global search finds it at 147°), but the frames from the flat sheet
// to it have invalid rulings that the keys do not repair; the seam also closes at 105–130°. The
// generator folds the final key to the nearest level that closes (near the 120° the sphere was
// designed for) and says so; the motion then meets the targets like the bundled one. With the
// final fold kept, it takes the band's closed state and ends at the key-frame limit.
TEST(GeneratedMotionFromAGuess, FoldsTheFinalKeyToWhereTheSeamClosesWhenTheGuessIsFarOff) {
    constexpr double kDeg = std::numbers::pi / 180.0;
    Project guess = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    guess.keyFrames = {guess.keyFrames.front(), guess.keyFrames.back()};
    KeyFrame& last = guess.keyFrames.back();
    last.fold.foldAngle.assign(5, 150.0 * kDeg);
    last.fold.torsion.assign(5, 0.0);
    last.pose = {};

    MotionGenerationOptions kept;
    kept.finalFoldMayMove = false;
    kept.maxKeyFrames = 2;  // the final state's search and the closure search alone
    const MotionGeneration stays = generateMotion(guess, kept);
    std::cout << "kept: " << stays.summary() << '\n';
    EXPECT_FALSE(stays.finalFoldMoved);
    // Near the asked fold: its band, plus what resampling the profile to more control values
    // moves the mean of the values by.
    EXPECT_NEAR(stays.finalMeanFold, 150.0 * kDeg, 2.0 * kept.finalMeanFoldTolerance);
    // A closed state exists in the band (a graded fold with torsion, found by the band's global
    // search; before issue 37 the run stopped there with "the final state does not close"), but
    // the frames from the flat sheet to it have invalid rulings and two key frames cannot repair
    // them: the fold kept, the run ends at the key-frame limit with its last frame closed.
    EXPECT_EQ(stays.stop, MotionGenerationStop::KeyFrameLimit) << stays.summary();
    EXPECT_EQ(stays.project.keyFrames.size(), 2u);
    {
        const Project& motion = stays.project;
        const SegmentBuilder builder = makeBuilder(motion, motion.exportSampling);
        const FrameEvaluation finalFrame = evaluateKeyFrame(builder, motion, 1);
        EXPECT_LE(finalFrame.gap.mean, kMeanGapTolerance);
        EXPECT_LE(finalFrame.gap.max, kMaxGapTolerance);
        EXPECT_TRUE(finalFrame.metrics.valid());
    }

    const MotionGeneration generated = generateMotion(guess, MotionGenerationOptions{});
    std::cout << "moved: " << generated.summary() << '\n';
    EXPECT_TRUE(generated.finalFoldMoved) << generated.summary();
    EXPECT_NEAR(generated.askedFinalMeanFold, 150.0 * kDeg, 1e-12);
    EXPECT_GT(generated.finalMeanFold, 100.0 * kDeg);
    EXPECT_LT(generated.finalMeanFold, 130.0 * kDeg);
    EXPECT_NE(generated.summary().find("where its seam closes"), std::string::npos);
    EXPECT_EQ(generated.stop, MotionGenerationStop::WithinTolerance) << generated.summary();
    const Worst result = measure(generated.project);
    EXPECT_LE(result.meanGap, kMeanGapTolerance);
    EXPECT_LE(result.maxGap, kMaxGapTolerance);
    EXPECT_EQ(result.invalid, 0);
    EXPECT_EQ(result.colliding, 0);
    EXPECT_LE(generated.project.keyFrames.size(), kMaxKeyFrames);
}

}  // namespace
}  // namespace rotafold
