// The inverse mode (MATH.md §1.8, §4.5, §7 test 9).
#include <gtest/gtest.h>

#include "core/test_support.h"
#include "rotafold/metrics.h"

namespace rotafold {
namespace {

using test::kDeg;

TEST(InverseMode, RoundTripsCaseC) {
    const SegmentBuilder builder = test::builderFor(test::creaseB(), 161);
    const SegmentShape forward = builder.build(test::foldC());
    RulingParameters rulings;
    for (int i = 0; i < 161; ++i) {
        rulings.leftAngle.push_back(forward.rulingsLeft[i].angle());
        rulings.rightAngle.push_back(forward.rulingsRight[i].angle());
    }
    rulings.foldAngleAtStart = forward.foldAngle[0];
    const InverseFold inverse(builder.pattern(), rulings, 160 * 8);
    double worstAlpha = 0.0, worstTorsion = 0.0;
    for (int i = 0; i < 161; ++i) {
        double alpha = 0.0, rate = 0.0, torsion = 0.0;
        inverse.evaluate(forward.arcLength[i], alpha, rate, torsion);
        worstAlpha = std::max(worstAlpha, std::abs(alpha - 0.5 * forward.foldAngle[i]));
        worstTorsion = std::max(worstTorsion, std::abs(torsion - forward.torsion[i]));
    }
    EXPECT_LT(worstAlpha, 5e-6);
    EXPECT_LT(worstTorsion, 2e-9);

    // rulings → angles → rulings: the inverse shape's rulings are the given ones and the mesh
    // built forward from the recovered fold has the same rulings.
    const SegmentShape inverseShape = builder.buildFromRulings(rulings);
    EXPECT_FALSE(inverseShape.foldInfeasible);
    const SegmentShape again = builder.build(inverse.toFoldParameters(161));
    double worstBeta = 0.0;
    for (int i = 1; i < 160; ++i) {
        worstBeta = std::max(
            worstBeta, std::abs(again.rulingsLeft[i].angle() - forward.rulingsLeft[i].angle()));
        worstBeta = std::max(
            worstBeta, std::abs(again.rulingsRight[i].angle() - forward.rulingsRight[i].angle()));
    }
    EXPECT_LT(worstBeta / kDeg, 0.05);
}

TEST(InverseMode, GivenRulingsConvergeAtThirdOrder) {  // §4.5
    RulingParameters rulings;
    for (double b : {80, 78, 75, 78, 82}) {
        rulings.leftAngle.push_back(b * kDeg);
    }
    for (double b : {95, 97, 100, 98, 95}) {
        rulings.rightAngle.push_back(b * kDeg);
    }
    rulings.foldAngleAtStart = 90 * kDeg;
    const SegmentShape coarse = test::builderFor(test::creaseB(), 81).buildFromRulings(rulings);
    const SegmentShape fine = test::builderFor(test::creaseB(), 161).buildFromRulings(rulings);
    EXPECT_NEAR(coarse.foldAngle.back() / kDeg, 100.86, 0.01);
    const SegmentMetrics m81 = measureSegment(coarse), m161 = measureSegment(fine);
    EXPECT_LT(m81.flatnessMax, 3e-5);
    EXPECT_LT(m81.angleSumErrorMax, 1e-6);
    EXPECT_LT(m81.isometryMax, 1.5e-5);
    EXPECT_GE(m81.flatnessMax / m161.flatnessMax, 6.0);
    EXPECT_LE(m81.flatnessMax / m161.flatnessMax, 9.0);
    for (double tau : coarse.torsion) {
        EXPECT_GT(tau, 0.9e-4);
        EXPECT_LT(tau, 2.1e-4);
    }
}

TEST(InverseMode, InfeasibleRulingsAreReported) {
    RulingParameters rulings;
    rulings.leftAngle = {20 * kDeg};
    rulings.rightAngle = {160 * kDeg};
    rulings.foldAngleAtStart = 170 * kDeg;
    const SegmentShape shape = test::builderFor(test::creaseB(), 41).buildFromRulings(rulings);
    EXPECT_TRUE(shape.foldInfeasible);
    EXPECT_FALSE(measureSegment(shape).valid());
    for (const Eigen::Vector3d& v : shape.vertices3d) {
        EXPECT_TRUE(v.allFinite());
    }
}

}  // namespace
}  // namespace rotafold
