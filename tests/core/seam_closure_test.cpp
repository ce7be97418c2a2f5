// Where a design closes (seam_closure.h): the bundled sphere's seam closes near its own fold,
// corpus design 12's only where its segments pass through each other, the result does not depend
// on the thread count, and bad options are refused.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/test_support.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics.h"
#include "rotafold/project_file.h"
#include "rotafold/seam_closure.h"

namespace rotafold {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double meanFold(const FoldParameters& fold) {
    double sum = 0.0;
    for (double rho : fold.foldAngle) {
        sum += rho;
    }
    return sum / static_cast<double>(fold.foldAngle.size());
}

// The sphere's final key frame folded naively (constant fold, no torsion) to 100°: its boundary
// creases meet by ~80° there (N = 6 needs 60°); a graded fold with torsion closes it at 100° and
// at every level up to 125°.
FoldParameters naiveSphereFold(double degrees) {
    FoldParameters fold;
    fold.foldAngle.assign(5, degrees * kDeg);
    fold.torsion.assign(5, 0.0);
    return fold;
}

SeamClosureOptions quickOptions() {
    SeamClosureOptions options;
    options.startsPerLevel = 2;
    options.evaluationsPerStart = 1200;
    return options;
}

TEST(SeamClosure, TheSpheresSeamClosesNearTheFoldItWasDesignedFor) {
    const Project sphere = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    const SegmentBuilder search = makeBuilder(sphere, searchSampling(sphere.editSampling));
    const SegmentBuilder verification = makeBuilder(sphere, test::samplingWith(81));
    ShapeOptimizerOptions shape;
    shape.foldAngleMax = 127.0 * kDeg;  // levels 100°, 105° … 125°
    shape.collisions.contactTolerance = sphere.motion.paperThickness;
    SeamClosureOptions options = quickOptions();
    options.lowestLevel = 100.0 * kDeg;
    const SeamClosureSearch result =
        findSeamClosures(search, naiveSphereFold(100.0), shape, options, nullptr, &verification);
    ASSERT_EQ(result.levels.size(), 6u);
    EXPECT_NEAR(result.symmetryTurn, std::numbers::pi / 3.0, 1e-12);
    for (std::size_t k = 0; k < result.levels.size(); ++k) {
        const SeamClosureLevel& level = result.levels[k];
        EXPECT_NEAR(level.meanFold, (100.0 + 5.0 * static_cast<double>(k)) * kDeg, 1e-12);
        EXPECT_NEAR(meanFold(level.fold), level.meanFold, 1e-9);  // the level is held exactly
        for (double tau : level.fold.torsion) {
            EXPECT_LE(std::abs(tau), shape.torsionBound + 1e-12);
        }
    }
    // The naive 100° state is far from closed; the search finds a closed seam within the levels
    // searched, with valid rulings at the verification sampling and its boundary creases meeting
    // by about 60°. (Closed states exist at every level: an independent search found 0.13 /
    // 0.79 mm at 99.3° without collisions; this reduced budget need not find that one.)
    ASSERT_FALSE(result.closing.empty()) << result.summary(100.0 * kDeg);
    const SeamClosureLevel& nearest = result.levels[static_cast<std::size_t>(result.closing[0])];
    EXPECT_LE(nearest.meanFold, 125.0 * kDeg + 1e-9);
    EXPECT_TRUE(nearest.rulingsValid);
    EXPECT_LE(nearest.gap, options.meanGapTolerance);
    EXPECT_LE(nearest.maxGap, options.maxGapTolerance);
    EXPECT_LE(nearest.collisionDepth, options.repairableDepth);
    // (a reduced budget: the paper's gap closes within 5° of the turn)
    EXPECT_NEAR(nearest.seam.turn, result.symmetryTurn, 5.0 * kDeg);
    const SegmentMetrics metrics = measureSegment(verification.build(nearest.fold));
    EXPECT_TRUE(metrics.valid());
    // Nearest first: every later closing level is at least as far from the asked fold.
    for (std::size_t k = 1; k < result.closing.size(); ++k) {
        EXPECT_GE(result.levels[static_cast<std::size_t>(result.closing[k])].meanFold,
                  nearest.meanFold - 1e-12);
    }
    EXPECT_NE(result.summary(100.0 * kDeg).find("its seam closes at a mean fold of"),
              std::string::npos);
}

// Corpus design 12 (7 segments, asked 117°): its seam closes near 150–160°, but there its
// segments pass through each other by more than 10 mm, so no level closes and the summary says
// why.
TEST(SeamClosure, ADesignWhoseClosedSeamIsNoFoldedStateSaysSo) {
    const Project design = makeDesignCorpus({})[12].project;
    const SegmentBuilder search = makeBuilder(design, design.editSampling);
    const SegmentBuilder verification = makeBuilder(design, test::samplingWith(81));
    ShapeOptimizerOptions shape;
    shape.collisions.contactTolerance = design.motion.paperThickness;
    shape.foldAngleMax = 158.0 * kDeg;  // the levels 151.6° and 156.6° on the grid through 116.6°
    SeamClosureOptions options;
    options.startsPerLevel = 2;
    options.lowestLevel = 150.0 * kDeg;
    options.threads = 2;
    const FoldParameters asked = design.keyFrames.back().fold;
    const SeamClosureSearch result =
        findSeamClosures(search, asked, shape, options, nullptr, &verification);
    ASSERT_EQ(result.levels.size(), 2u);
    bool seamClosed = false;
    for (const SeamClosureLevel& level : result.levels) {
        if (level.seamCloses) {
            seamClosed = true;
            EXPECT_GT(level.collisionDepth, 10.0);
            EXPECT_FALSE(level.closes);
        }
    }
    EXPECT_TRUE(seamClosed) << result.summary(meanFold(asked));
    EXPECT_TRUE(result.closing.empty());
    EXPECT_NE(result.summary(meanFold(asked)).find("passing through each other"), std::string::npos)
        << result.summary(meanFold(asked));
}

TEST(SeamClosure, GivesTheSameLevelsOnOneAndTwoThreadsAndReportsEachLevel) {
    const Project sphere = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    const SegmentBuilder search = makeBuilder(sphere, searchSampling(sphere.editSampling));
    ShapeOptimizerOptions shape;
    shape.foldAngleMax = 126.0 * kDeg;
    SeamClosureOptions options = quickOptions();
    options.evaluationsPerStart = 300;
    options.lowestLevel = 110.0 * kDeg;
    options.threads = 1;
    int reports = 0, lastDone = 0, levelCount = 0;
    options.progress = [&](int done, int levels) {
        ++reports;
        EXPECT_EQ(done, lastDone + 1);  // one level at a time, never backwards
        lastDone = done;
        levelCount = levels;
    };
    const SeamClosureSearch one = findSeamClosures(search, naiveSphereFold(100.0), shape, options);
    EXPECT_EQ(reports, static_cast<int>(one.levels.size()));
    EXPECT_EQ(levelCount, static_cast<int>(one.levels.size()));
    options.progress = {};
    options.threads = 2;
    const SeamClosureSearch two = findSeamClosures(search, naiveSphereFold(100.0), shape, options);
    ASSERT_EQ(one.levels.size(), two.levels.size());
    for (std::size_t k = 0; k < one.levels.size(); ++k) {
        EXPECT_EQ(one.levels[k].fold, two.levels[k].fold);
        EXPECT_EQ(one.levels[k].gap, two.levels[k].gap);
        EXPECT_EQ(one.levels[k].collisionDepth, two.levels[k].collisionDepth);
    }
    EXPECT_EQ(one.closing, two.closing);
}

TEST(SeamClosure, RefusesBadOptions) {
    SeamClosureOptions options;
    EXPECT_NO_THROW(options.validate());
    options.levelStep = 0.0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.startsPerLevel = 0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.turnWeight = -1.0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.repairableDepth = std::nan("");
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.threads = -1;
    EXPECT_THROW(options.validate(), InvalidInputError);
}

}  // namespace
}  // namespace rotafold
