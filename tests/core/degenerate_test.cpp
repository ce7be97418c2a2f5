// Degenerate cases (MATH.md §2, §7 test 10): flat limit, straight pieces, inflections, bad input.
#include <gtest/gtest.h>

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/metrics.h"

namespace rotafold {
namespace {

using test::kDeg;

bool allFinite(const SegmentShape& shape) {
    for (const Eigen::Vector3d& v : shape.vertices3d) {
        if (!v.allFinite()) {
            return false;
        }
    }
    for (const Eigen::Vector2d& v : shape.vertices2d) {
        if (!v.allFinite()) {
            return false;
        }
    }
    return true;
}

TEST(Degenerate, FlatLimitIsTheLimitOfSmallFolds) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    const FoldParameters direction = test::constantFold(90, 3.5e-3);
    BuildOptions options;
    options.flatLimitDirection = direction;
    const SegmentShape limit = builder.build(FoldParameters{}, options);
    const double epsilon = 1e-3;
    const SegmentShape small = builder.build(test::constantFold(90 * epsilon, 3.5e-3 * epsilon));
    double worst = 0.0;
    for (int i = 0; i < 81; ++i) {
        worst =
            std::max(worst, std::abs(limit.rulingsLeft[i].angle() - small.rulingsLeft[i].angle()));
        worst = std::max(worst,
                         std::abs(limit.rulingsRight[i].angle() - small.rulingsRight[i].angle()));
    }
    EXPECT_LT(worst / kDeg, 1e-5);
    EXPECT_NEAR(limit.rulingsLeft[0].angle() / kDeg, 30.56291005237255, 1e-8);
    // Without a direction the flat rulings are perpendicular to the crease.
    const SegmentShape undirected = builder.build(FoldParameters{});
    EXPECT_DOUBLE_EQ(undirected.rulingsLeft[10].angle(), 0.5 * std::numbers::pi);
    EXPECT_TRUE(measureSegment(undirected).valid());
}

// Found by fuzzing: a flat fold with torsion is no limit of small folds — the crease twists
// while the paper is meant to lie flat, so the mesh cannot be the flat sheet. Its rulings are the
// limit cot β → ±∞ (tangent, §2.4): the frame is reported invalid instead of built as a torn
// "valid" mesh.
TEST(Degenerate, AFlatFoldWithTorsionHasTangentRulingsAndIsInvalid) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    FoldParameters twistedFlat = test::constantFold(0, 0.0);
    twistedFlat.torsion = {1e-3, 0.0, 0.0, 0.0, 0.0};
    BuildOptions options;
    options.flatLimitDirection = test::constantFold(90, 3.5e-3);
    const SegmentShape shape = builder.build(twistedFlat, options);
    EXPECT_TRUE(allFinite(shape));
    EXPECT_GT(shape.tangentRulingCount(), 0);
    EXPECT_FALSE(measureSegment(shape).valid());
    // Untwisted, the same flat fold takes the limit rulings and is the flat sheet.
    const SegmentShape flat = builder.build(test::constantFold(0, 0.0), options);
    const SegmentMetrics metrics = measureSegment(flat);
    EXPECT_TRUE(metrics.valid());
    EXPECT_LT(metrics.isometryMax, 1e-9);
}

CreasePatternSpec straightPiece() {
    CreasePatternSpec spec = test::creaseA();
    spec.creaseStartAngle = -12 * kDeg;
    spec.creaseCurvature = {0.003, 0.0, 0.0, 0.003};
    return spec;
}

TEST(Degenerate, StraightPieceWithTorsionIsInvalid) {
    const SegmentBuilder builder = test::builderFor(straightPiece(), 81);
    const SegmentShape good = builder.build(test::constantFold(90, 0.0));
    EXPECT_NEAR(good.rulingsLeft[40].angle() / kDeg, 90.0,
                1e-9);  // s = L/2 lies on the straight piece
    const SegmentMetrics goodMetrics = measureSegment(good);
    EXPECT_TRUE(goodMetrics.valid());
    EXPECT_LT(goodMetrics.flatnessMax, 1e-3);
    const SegmentShape twisted = builder.build(test::constantFold(90, 2e-4));
    EXPECT_FALSE(measureSegment(twisted).valid());
    EXPECT_GT(twisted.tangentRulingCount(), 0);
    EXPECT_TRUE(allFinite(twisted));
    FoldParameters varying = test::constantFold(90, 0.0);
    varying.foldAngle = {80 * kDeg, 90 * kDeg, 100 * kDeg};
    EXPECT_FALSE(measureSegment(builder.build(varying)).valid());
}

TEST(Degenerate, InflectionNeedsZeroTorsion) {
    CreasePatternSpec spec = test::creaseA();
    spec.creaseStartAngle = 0.0;
    spec.creaseCurvature = {0.004, 0.0, -0.004};
    const SegmentBuilder builder = test::builderFor(spec, 81);
    const SegmentShape good = builder.build(test::constantFold(90, 0.0));
    EXPECT_NEAR(good.rulingsLeft[40].angle() / kDeg, 90.0, 1e-9);
    EXPECT_NEAR(good.rulingsRight[40].angle() / kDeg, 90.0, 1e-9);
    EXPECT_TRUE(measureSegment(good).valid());
    const SegmentShape twisted = builder.build(test::constantFold(90, 1e-4));
    EXPECT_NEAR(twisted.rulingsLeft[40].angle(), 0.0, 1e-12);
    const SegmentMetrics metrics = measureSegment(twisted);
    EXPECT_FALSE(metrics.valid());
    EXPECT_GT(metrics.rulingCrossingCount(), 0);
    EXPECT_TRUE(allFinite(twisted));
}

TEST(Degenerate, BadInputGivesClearErrors) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 41);
    FoldParameters fold = test::constantFold(90, 0.0);
    fold.foldAngle = {std::nan("")};
    EXPECT_THROW(builder.build(fold), InvalidInputError);
    fold.foldAngle = {180 * kDeg};
    EXPECT_THROW(builder.build(fold), InvalidInputError);
    fold = test::constantFold(90, std::numeric_limits<double>::infinity());
    EXPECT_THROW(builder.build(fold), InvalidInputError);
    fold.foldAngle.clear();
    EXPECT_THROW(builder.build(fold), InvalidInputError);
    EXPECT_THROW(test::builderFor(test::creaseA(), 2), InvalidInputError);
    Sampling sampling;
    sampling.integratorSubsteps = 0;
    EXPECT_THROW(SegmentBuilder(CreasePattern(test::creaseA()), sampling), InvalidInputError);
    RulingParameters flatRulings;
    flatRulings.leftAngle = {1.0};
    flatRulings.rightAngle = {2.0};
    flatRulings.foldAngleAtStart = 0.0;  // rulings do not determine the flat state
    EXPECT_THROW(builder.buildFromRulings(flatRulings), InvalidInputError);
}

TEST(Degenerate, NearlyFullFoldStaysFinite) {
    for (double rho : {-179.9, -120.0, -1e-7, 1e-7, 179.9}) {
        const SegmentShape shape =
            test::builderFor(test::creaseB(), 41).build(test::constantFold(rho, 0.0));
        EXPECT_TRUE(allFinite(shape)) << rho;
    }
}

TEST(Degenerate, EveryNFromThreeToSixtyFourBuilds) {
    for (int n : {3, 4, 5, 8, 12, 24, 64}) {
        CreasePatternSpec spec = test::creaseA();
        spec.segmentCount = n;
        spec.creaseStartAngle = 0.0;
        spec.creaseCurvature = {0.0};
        const SegmentShape shape = test::builderFor(spec, 21).build(test::constantFold(60, 0.0));
        EXPECT_TRUE(allFinite(shape)) << n;
        EXPECT_TRUE(measureSegment(shape).valid()) << n;
    }
}

}  // namespace
}  // namespace rotafold
