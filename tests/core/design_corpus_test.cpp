// The seeded design corpus: reproducible, spread over its ranges, every design a valid project
// with a naive final key frame; the crease start-angle search; fold resampling.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "core/test_support.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(DesignCorpus, TheSameSeedGivesTheSameDesignsAndALargerCountKeepsThem) {
    DesignCorpusOptions options;
    const std::vector<CorpusDesign> first = makeDesignCorpus(options);
    const std::vector<CorpusDesign> again = makeDesignCorpus(options);
    ASSERT_EQ(first.size(), 20u);
    options.count = 22;
    const std::vector<CorpusDesign> longer = makeDesignCorpus(options);
    for (std::size_t k = 0; k < first.size(); ++k) {
        EXPECT_EQ(first[k].project, again[k].project) << k;
        EXPECT_EQ(first[k].name, again[k].name);
        EXPECT_EQ(first[k].project, longer[k].project) << k;
    }
    options.seed = 2;
    options.count = 20;
    const std::vector<CorpusDesign> other = makeDesignCorpus(options);
    int differing = 0;
    for (std::size_t k = 0; k < first.size(); ++k) {
        differing += first[k].project.pattern == other[k].project.pattern ? 0 : 1;
    }
    EXPECT_EQ(differing, 20);
}

TEST(DesignCorpus, TwentyDesignsCoverEveryRangeWithValidNaiveProjects) {
    const DesignCorpusOptions options;
    const std::vector<CorpusDesign> corpus = makeDesignCorpus(options);
    std::set<int> segments, creaseValues;
    std::set<RimShape> rims;
    double lowestK = 1.0, highestK = -1.0, lowestFold = 10.0, highestFold = 0.0;
    for (const CorpusDesign& design : corpus) {
        const Project& p = design.project;
        EXPECT_NO_THROW(p.validate()) << design.name;
        segments.insert(p.pattern.segmentCount);
        creaseValues.insert(static_cast<int>(p.pattern.creaseCurvature.size()));
        rims.insert(p.pattern.rim);
        lowestK = std::min(lowestK, p.pattern.boundaryCurvature);
        highestK = std::max(highestK, p.pattern.boundaryCurvature);
        EXPECT_LE(std::abs(p.pattern.boundaryCurvature), options.maxBoundaryCurvature);
        // The crease ends on the middle of the rim.
        EXPECT_NEAR(CreasePattern(p.pattern).creaseEnd().y(), 0.0, 1e-6) << design.name;
        // Flat and a naive final key frame: constant fold, no torsion, the identity pose.
        ASSERT_EQ(p.keyFrames.size(), 2u);
        EXPECT_TRUE(p.keyFrames.front().fold.isFlat());
        const KeyFrame& last = p.keyFrames.back();
        EXPECT_EQ(last.frame, options.frameCount - 1);
        for (double rho : last.fold.foldAngle) {
            EXPECT_EQ(rho, design.finalFold);
        }
        for (double tau : last.fold.torsion) {
            EXPECT_EQ(tau, 0.0);
        }
        EXPECT_EQ(last.pose, SegmentPose{});
        lowestFold = std::min(lowestFold, design.finalFold);
        highestFold = std::max(highestFold, design.finalFold);
        // A normal project: it survives the file format.
        EXPECT_EQ(parseProject(serializeProject(p), design.name), p);
    }
    EXPECT_EQ(segments.size(), 13u);  // every N in 4 … 16
    EXPECT_EQ(*segments.begin(), 4);
    EXPECT_EQ(*segments.rbegin(), 16);
    EXPECT_EQ(creaseValues, (std::set<int>{1, 2, 3}));
    EXPECT_EQ(rims.size(), 2u);
    EXPECT_LT(lowestK, -0.75 * options.maxBoundaryCurvature);
    EXPECT_GT(highestK, 0.75 * options.maxBoundaryCurvature);
    EXPECT_LT(lowestFold, 90.0 * kDeg);
    EXPECT_GT(highestFold, 130.0 * kDeg);
}

TEST(DesignCorpus, RefusesBadOptions) {
    DesignCorpusOptions options;
    options.count = 0;
    EXPECT_THROW(makeDesignCorpus(options), InvalidInputError);
    options = {};
    options.minSegments = 2;
    EXPECT_THROW(makeDesignCorpus(options), InvalidInputError);
    options = {};
    options.maxFinalFold = 4.0;
    EXPECT_THROW(makeDesignCorpus(options), InvalidInputError);
}

TEST(CreaseStartAngle, FindsTheBundledSpheresStartAngle) {
    // The sphere's crease was placed to end on the rim's middle (MATH.md §4.2, crease A).
    CreasePatternSpec spec = test::creaseA();
    const double expected = spec.creaseStartAngle;
    spec.creaseStartAngle = 0.0;
    EXPECT_NEAR(creaseStartAngleToRimMiddle(spec), expected, 1e-9);
}

TEST(CreaseStartAngle, ACreaseThatCannotReachTheRimsMiddleIsRefused) {
    CreasePatternSpec spec;
    spec.segmentCount = 16;
    spec.creaseCurvature = {0.01};  // turns 2 rad over the boundary length: leaves the segment
    EXPECT_THROW(creaseStartAngleToRimMiddle(spec), GeometryError);
}

TEST(ResampleFold, KeepsConstantsAndTheOldControlValuesAndRoundTrips) {
    FoldParameters constant;
    constant.foldAngle.assign(5, 1.25);
    constant.torsion.assign(5, 0.0);
    const FoldParameters finer = resampleFold(constant, 9);
    ASSERT_EQ(finer.foldAngle.size(), 9u);
    for (std::size_t j = 0; j < 9; ++j) {
        EXPECT_EQ(finer.foldAngle[j], 1.25);
        EXPECT_EQ(finer.torsion[j], 0.0);
    }
    const FoldParameters c = test::foldC();
    const FoldParameters nine = resampleFold(c, 9);
    for (std::size_t j = 0; j < 5; ++j) {  // old point j is new point 2j
        EXPECT_NEAR(nine.foldAngle[2 * j], c.foldAngle[j], 1e-15);
        EXPECT_NEAR(nine.torsion[2 * j], c.torsion[j], 1e-18);
    }
    const FoldParameters back = resampleFold(nine, 5);
    for (std::size_t j = 0; j < 5; ++j) {
        EXPECT_NEAR(back.foldAngle[j], c.foldAngle[j], 1e-15);
    }
    EXPECT_TRUE(resampleFold(FoldParameters{}, 7).isFlat());
    EXPECT_THROW(resampleFold(c, 0), InvalidInputError);
}

}  // namespace
}  // namespace rotafold
