// Make It Fold on a design known not to close (issue 37): corpus design d15 of seed 1, for which
// neither Generate Motion nor the independent search of closure_oracle.h finds a closed state.
// The repair must propose a pattern that closes within the fold band, say what it changed, keep
// what it may not change, give the same result on one and two threads, and the repaired design
// must then pass Generate Motion. Slow (a minute): label acceptance.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rotafold/collision.h"
#include "rotafold/design_corpus.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics.h"
#include "rotafold/motion_generator.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/repair.h"

namespace rotafold {
namespace {

constexpr double kPaperThickness = 0.1;  // [mm]

double meanOf(const std::vector<double>& values) {
    double sum = 0.0;
    for (double v : values) {
        sum += v;
    }
    return sum / static_cast<double>(values.size());
}

TEST(RepairAcceptance, ADesignKnownNotToCloseIsRepairedAndThenGeneratesAMotion) {
    const CorpusDesign design = makeDesignCorpus(DesignCorpusOptions{})[15];
    const Project& original = design.project;
    RepairOptions options;
    options.threads = 2;
    const Repair repair = repairDesign(original, options);
    ASSERT_FALSE(repair.alreadyCloses);
    EXPECT_FALSE(repair.designState.closes);
    ASSERT_FALSE(repair.alternatives.empty()) << repair.summary();
    EXPECT_LE(repair.alternatives.size(), 3u);
    const double asked = meanOf(original.keyFrames.back().fold.foldAngle);
    double previous = 0.0;
    for (const RepairAlternative& a : repair.alternatives) {
        SCOPED_TRACE(a.describe());
        const CreasePatternSpec& spec = a.project.pattern;
        // Neither the rim nor N without leave; something did change, and the report says what.
        EXPECT_EQ(spec.segmentCount, original.pattern.segmentCount);
        EXPECT_EQ(spec.rim, original.pattern.rim);
        EXPECT_NE(spec, original.pattern);
        EXPECT_FALSE(a.changes.empty());
        // Nearest first, and the distance is the documented one.
        EXPECT_GE(a.distance, previous);
        previous = a.distance;
        const PatternDisplacement d =
            patternDistance(CreasePattern(original.pattern, original.exportSampling.curveSegments),
                            CreasePattern(spec, original.exportSampling.curveSegments));
        EXPECT_NEAR(a.distance, d.rms, 1e-9);
        // Its closed state is the final key, within the band, and an evaluation of our own at the
        // export sampling agrees that it closes: gaps within the defaults (the pose optimised
        // again from the identity), no crossing, no collision deeper than the paper.
        ASSERT_EQ(a.project.keyFrames.size(), 2u);
        const KeyFrame& final = a.project.keyFrames.back();
        EXPECT_NEAR(meanOf(final.fold.foldAngle), a.state.meanFold, 1e-12);
        EXPECT_LE(std::abs(a.state.meanFold - asked), options.foldBand + 1e-9);
        const SegmentBuilder builder = makeBuilder(a.project, a.project.exportSampling);
        const SegmentShape shape = builder.build(final.fold);
        PoseOptimizerOptions poseOptions;
        poseOptions.gapSamples = a.project.editSampling.gapSamples;
        const PoseOptimization posed =
            PoseOptimizer(poseOptions).optimize(shape, builder.pattern(), SegmentPose{});
        EXPECT_LE(posed.gapAfter, 0.25);
        EXPECT_LE(posed.maxGapAfter, 1.0);
        const SegmentMetrics rulings = measureRulings(shape);
        EXPECT_TRUE(rulings.valid());
        EXPECT_EQ(rulings.rulingCrossingCount(), 0);
        CollisionOptions contact;
        contact.contactTolerance = kPaperThickness;
        EXPECT_TRUE(findCollisions(shape, final.pose, spec.segmentCount, contact).empty());
    }
    // The repaired design folds: Generate Motion meets the defaults.
    MotionGenerationOptions generation;
    generation.threads = 2;
    const MotionGeneration generated =
        generateMotion(repair.alternatives.front().project, generation);
    EXPECT_EQ(generated.stop, MotionGenerationStop::WithinTolerance) << generated.summary();
    EXPECT_LE(generated.worstMeanGap, 0.25);
    // One thread or two: the same alternatives.
    options.threads = 1;
    const Repair single = repairDesign(original, options);
    ASSERT_EQ(single.alternatives.size(), repair.alternatives.size());
    for (std::size_t k = 0; k < single.alternatives.size(); ++k) {
        EXPECT_EQ(single.alternatives[k].project, repair.alternatives[k].project);
        EXPECT_EQ(single.alternatives[k].distance, repair.alternatives[k].distance);
    }
    EXPECT_EQ(single.evaluations, repair.evaluations);
}

}  // namespace
}  // namespace rotafold
