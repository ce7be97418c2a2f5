// The forward mode on the verification segments: MATH.md §7 tests 3–8 and the reference states.
#include <gtest/gtest.h>

#include <random>

#include <cmath>
#include <set>

#include "core/test_support.h"
#include "rotafold/frenet.h"
#include "rotafold/metrics.h"
#include "rotafold/segment_edges.h"

namespace rotafold {
namespace {

using test::kDeg;

double maxFlatDeviation(const SegmentShape& shape) {
    double worst = 0.0;
    for (std::size_t v = 0; v < shape.vertices2d.size(); ++v) {
        const Eigen::Vector3d flat(shape.vertices2d[v].x(), shape.vertices2d[v].y(), 0.0);
        worst = std::max(worst, (shape.vertices3d[v] - flat).norm());
    }
    return worst;
}

TEST(SegmentBuilder, FlatStateEqualsThePattern) {  // test 3
    for (int n : {41, 81}) {
        const SegmentShape shape = test::builderFor(test::creaseB(), n).build(FoldParameters{});
        EXPECT_LT(maxFlatDeviation(shape), 1e-8) << "n = " << n;
    }
}

TEST(SegmentBuilder, ConesAreExactlyPlanar) {  // test 4, case A
    const SegmentShape shape =
        test::builderFor(test::creaseA(), 81).build(test::constantFold(90, 0));
    EXPECT_LT(maxFlatness(shape), 1e-10);
    EXPECT_LT(maxAngleSumError(shape), 1e-10);
    const double h = CreasePattern(test::creaseA()).creaseLength() / 80.0;
    const double k2d = 1.0 / 380.0;
    const double kappa = k2d / std::cos(45 * kDeg);
    EXPECT_LE(maxIsometryError(shape), 1.05 * h * h * h * (kappa * kappa - k2d * k2d) / 24.0);
}

TEST(SegmentBuilder, RulingSignIsTheDevelopableOne) {  // test 5, case C
    const SegmentBuilder at81 = test::builderFor(test::creaseB(), 81);
    const SegmentBuilder at41 = test::builderFor(test::creaseB(), 41);
    const double flat81 = maxFlatness(at81.build(test::foldC()));
    const double flat41 = maxFlatness(at41.build(test::foldC()));
    EXPECT_LT(flat81, 2.0e-4);
    EXPECT_GE(flat41 / flat81, 6.0);
    EXPECT_LE(flat41 / flat81, 8.5);
    BuildOptions flipped;
    flipped.rulingFormula = RulingFormula::TorsionSignFlipped;
    EXPECT_GT(maxFlatness(at81.build(test::foldC(), flipped)), 5e-2);
    flipped.rulingFormula = RulingFormula::FoldRateSignFlipped;
    EXPECT_GT(maxFlatness(at81.build(test::foldC(), flipped)), 5e-2);
}

TEST(SegmentBuilder, CaseCMatchesReferenceValues) {  // test 6
    const auto& ref = test::referenceValues()["caseC_n81"];
    const SegmentShape shape = test::builderFor(test::creaseB(), 81).build(test::foldC());
    const Eigen::Vector3d& end = shape.vertices3d[80];
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(end[c], ref["X_end"][c].get<double>(), 1e-8);
        EXPECT_NEAR(shape.frames[80](c, 0), ref["T_end"][c].get<double>(), 1e-8);
    }
    EXPECT_NEAR(shape.rulingsLeft[40].angle() / kDeg, 71.25767294572218, 1e-8);
    EXPECT_NEAR(shape.rulingsRight[40].angle() / kDeg, 97.93054687613134, 1e-8);
    for (int j = 0; j < 5; ++j) {
        EXPECT_NEAR(shape.rulingsLeft[20 * j].angle() / kDeg, ref["beta_L_deg"][j].get<double>(),
                    1e-8);
        EXPECT_NEAR(shape.rulingsRight[20 * j].angle() / kDeg, ref["beta_R_deg"][j].get<double>(),
                    1e-8);
        EXPECT_NEAR(shape.rulingsLeft[20 * j].length, ref["ell_L"][j].get<double>(), 1e-7);
        EXPECT_NEAR(shape.rulingsRight[20 * j].length, ref["ell_R"][j].get<double>(), 1e-7);
    }
    EXPECT_NEAR(shape.rulingsLeft[40].length, 68.20190493094152, 1e-7);
    EXPECT_NEAR(shape.rulingsRight[40].length, 43.456809528576116, 1e-7);
    EXPECT_EQ(shape.rulingsLeft[40].endLabel, LoopLabel::LeftBoundary);
    EXPECT_EQ(shape.rulingsRight[40].endLabel, LoopLabel::RightBoundary);
    const Eigen::Vector3d& endLeft = shape.vertices3d[shape.rulingsLeft[40].endVertex];
    const Eigen::Vector3d& endRight = shape.vertices3d[shape.rulingsRight[40].endVertex];
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(endLeft[c], ref["E_L40"][c].get<double>(), 1e-7);
        EXPECT_NEAR(endRight[c], ref["E_R40"][c].get<double>(), 1e-7);
    }
    const SegmentMetrics metrics = measureSegment(shape);
    EXPECT_NEAR(metrics.flatnessMax, ref["flat_vp_max"].get<double>(), 2e-6);
    EXPECT_LT(metrics.angleSumErrorMax, 6e-6);
    EXPECT_LT(metrics.isometryMax, 1e-5);
    EXPECT_LT(metrics.foldErrorMax, 2e-3);
    EXPECT_TRUE(metrics.valid());
    int sizes[6] = {0, 0, 0, 0, 0, 0};
    for (const Face& face : shape.faces) {
        ++sizes[std::min<std::size_t>(static_cast<std::size_t>(face.vertexCount), 5)];
    }
    EXPECT_EQ(shape.faces.size(), 161u);
    EXPECT_EQ(sizes[3], 4);
    EXPECT_EQ(sizes[4], 156);
    EXPECT_EQ(sizes[5], 1);
}

TEST(SegmentBuilder, SurfaceNormalsEncloseTheFoldAngle) {  // §1.6
    const SegmentShape shape = test::builderFor(test::creaseB(), 81).build(test::foldC());
    for (int i = 0; i < 81; ++i) {
        const Eigen::Vector3d& nL = shape.surfaceNormalLeft[i];
        const Eigen::Vector3d& nR = shape.surfaceNormalRight[i];
        const Eigen::Vector3d tangent = shape.frames[i].col(0);
        EXPECT_NEAR(nL.dot(nR), std::cos(shape.foldAngle[i]), 1e-12);
        EXPECT_NEAR(nR.cross(nL).dot(tangent), std::sin(shape.foldAngle[i]), 1e-12);
        // Each normal is perpendicular to its surface's ruling and to the crease.
        EXPECT_NEAR(nL.dot(shape.rulingsLeft[i].direction3d), 0.0, 1e-12);
        EXPECT_NEAR(nR.dot(shape.rulingsRight[i].direction3d), 0.0, 1e-12);
        EXPECT_NEAR(nL.dot(tangent), 0.0, 1e-12);
    }
}

// Dense samplings take fewer sub-steps (sampling.h): the crease is integrated no finer than in
// 640 steps, which is already exact to round-off of the mesh.
TEST(SegmentBuilder, DenseSamplingsTakeFewerSubstepsAtTheSameAccuracy) {
    auto substeps = [](int samples, int requested) {
        Sampling sampling = test::samplingWith(samples);
        sampling.integratorSubsteps = requested;
        return integrationSubsteps(sampling);
    };
    EXPECT_EQ(substeps(41, 4), 4);
    EXPECT_EQ(substeps(161, 4), 4);
    EXPECT_EQ(substeps(321, 4), 2);
    EXPECT_EQ(substeps(641, 4), 1);
    EXPECT_EQ(substeps(1000, 4), 1);
    EXPECT_EQ(substeps(41, 1), 1);
    EXPECT_EQ(substeps(41, 64), 16);
    // Against a 200 000-step integration of the closed state's crease: one sub-step at n = 1000
    // stays more accurate than the editing default (n = 41, 4 sub-steps) and far below the
    // 1e-4 mm of the metrics. (PCHIP's kinks inside a step cost Magnus-4 its order there.)
    const FoldParameters closed = test::referenceFold("closed");
    const CreasePattern pattern(test::creaseA());
    const Pchip rho(closed.foldAngle, pattern.creaseLength());
    const Pchip tau(closed.torsion, pattern.creaseLength());
    const SegmentShape editing = test::builderFor(test::creaseA(), 41).build(closed);
    FrenetFrame start;
    start.position = editing.vertices3d[0];
    start.frame = editing.frames[0];
    const FrenetFrame exact = integrateFrenet(
        start, 0.0, pattern.creaseLength(), 200000, [&](double s, double& kappa, double& torsion) {
            kappa = pattern.creaseCurvature().value(s) / std::cos(0.5 * rho.value(s));
            torsion = tau.value(s);
        });
    const SegmentShape dense = test::builderFor(test::creaseA(), 1000).build(closed);
    const double denseError = (dense.vertices3d[999] - exact.position).norm();
    const double editingError = (editing.vertices3d[40] - exact.position).norm();
    EXPECT_LT(denseError, 2e-9);
    EXPECT_LT(denseError, editingError);
    EXPECT_LT((dense.frames[999] - exact.frame).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(SegmentBuilder, RebuildingIntoAReusedShapeEqualsAFreshBuild) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    BuildOptions towardsDome;
    towardsDome.flatLimitDirection = test::referenceFold("dome");
    // First a denser shape: the per-sample arrays shrink and every field is written again.
    SegmentShape reused = test::builderFor(test::creaseA(), 161).build(test::referenceFold("dome"));
    // Different topologies one after the other: rulings end on other edges in each.
    for (const char* key : {"closed", "dome", "flat", "closed"}) {
        const BuildOptions options = std::string(key) == "flat" ? towardsDome : BuildOptions{};
        builder.build(test::referenceFold(key), options, reused);
        const SegmentShape fresh = builder.build(test::referenceFold(key), options);
        ASSERT_EQ(reused.vertices3d, fresh.vertices3d) << key;
        ASSERT_EQ(reused.vertices2d, fresh.vertices2d) << key;
        ASSERT_EQ(reused.faceVertexIndices, fresh.faceVertexIndices) << key;
        ASSERT_EQ(reused.faces.size(), fresh.faces.size()) << key;
        ASSERT_EQ(reused.leftBoundary.vertices, fresh.leftBoundary.vertices) << key;
        ASSERT_EQ(reused.rightBoundary.arcLength, fresh.rightBoundary.arcLength) << key;
        ASSERT_EQ(reused.rulingsLeft.size(), fresh.rulingsLeft.size()) << key;
        ASSERT_EQ(reused.frames.size(), fresh.frames.size()) << key;
        ASSERT_EQ(reused.foldInfeasible, fresh.foldInfeasible) << key;
        for (Side side : {Side::Left, Side::Right}) {
            for (int i = 0; i < 81; ++i) {
                const Ruling& a = reused.rulings(side)[i];
                const Ruling& b = fresh.rulings(side)[i];
                ASSERT_EQ(a.endLabel, b.endLabel) << key << i;
                ASSERT_EQ(a.endVertex, b.endVertex) << key << i;
                ASSERT_EQ(a.endEdge, b.endEdge) << key << i;
                ASSERT_EQ(a.endSigma, b.endSigma) << key << i;
                ASSERT_EQ(a.length, b.length) << key << i;
                ASSERT_EQ(a.cosAngle, b.cosAngle) << key << i;
                ASSERT_EQ(a.sinAngle, b.sinAngle) << key << i;
                ASSERT_EQ(a.tangent, b.tangent) << key << i;
                ASSERT_EQ(a.direction3d, b.direction3d) << key << i;
            }
        }
    }
}

TEST(SegmentBuilder, RulingLengthsAreExactIn3D) {  // test 7
    const SegmentShape shape = test::builderFor(test::creaseB(), 81).build(test::foldC());
    for (Side side : {Side::Left, Side::Right}) {
        for (int i = 0; i < 81; ++i) {
            const Ruling& ruling = shape.rulings(side)[i];
            const double length = (shape.vertices3d[ruling.endVertex] - shape.vertices3d[i]).norm();
            EXPECT_LT(std::abs(length - ruling.length), 1e-9);
        }
    }
}

TEST(SegmentBuilder, ConvergesAtThirdOrder) {  // test 8
    const SegmentMetrics m81 =
        measureSegment(test::builderFor(test::creaseB(), 81).build(test::foldC()));
    const SegmentMetrics m161 =
        measureSegment(test::builderFor(test::creaseB(), 161).build(test::foldC()));
    for (auto [coarse, fine] : {std::pair{m81.flatnessMax, m161.flatnessMax},
                                std::pair{m81.angleSumErrorMax, m161.angleSumErrorMax},
                                std::pair{m81.isometryMax, m161.isometryMax}}) {
        EXPECT_GE(coarse / fine, 6.0);
        EXPECT_LE(coarse / fine, 9.0);
    }
    EXPECT_GE(m81.foldErrorMax / m161.foldErrorMax, 3.5);
    EXPECT_LE(m81.foldErrorMax / m161.foldErrorMax, 4.5);
}

struct ReferenceState {
    const char* key;
    int n;
};

class ReferenceStates : public ::testing::TestWithParam<ReferenceState> {};

TEST_P(ReferenceStates, RulingEndsAndDevelopabilityMatchThePrototype) {
    const auto& [key, n] = GetParam();
    const auto& state = test::referenceExample()[key];
    const auto& result = state["results"]["n" + std::to_string(n)];
    BuildOptions options;
    if (std::string(key) == "flat") {
        options.flatLimitDirection = test::referenceFold("dome");
    }
    const SegmentShape shape =
        test::builderFor(test::creaseA(), n).build(test::referenceFold(key), options);
    int endsLeft[3] = {0, 0, 0}, endsRight[3] = {0, 0, 0};  // boundary, rim, none
    for (int i = 0; i < n; ++i) {
        for (auto [ruling, ends] : {std::pair{&shape.rulingsLeft[i], endsLeft},
                                    std::pair{&shape.rulingsRight[i], endsRight}}) {
            if (!ruling->endLabel) {
                ++ends[2];
            } else {
                ++ends[*ruling->endLabel == LoopLabel::Edge ? 1 : 0];
            }
        }
    }
    EXPECT_EQ(endsLeft[0], result["ends_L"]["B+"].get<int>());
    EXPECT_EQ(endsLeft[1], result["ends_L"]["rim"].get<int>());
    EXPECT_EQ(endsLeft[2], result["ends_L"]["null"].get<int>());
    EXPECT_EQ(endsRight[0], result["ends_R"]["B-"].get<int>());
    EXPECT_EQ(endsRight[1], result["ends_R"]["rim"].get<int>());
    EXPECT_EQ(endsRight[2], result["ends_R"]["null"].get<int>());
    // The prototype reports [min, max] of the ruling angles over the samples.
    for (Side side : {Side::Left, Side::Right}) {
        double low = 180.0, high = 0.0;
        for (const Ruling& ruling : shape.rulings(side)) {
            low = std::min(low, ruling.angle() / kDeg);
            high = std::max(high, ruling.angle() / kDeg);
        }
        const auto& range = result[side == Side::Left ? "beta_L_deg" : "beta_R_deg"];
        EXPECT_NEAR(low, range[0].get<double>(), 1e-8);
        EXPECT_NEAR(high, range[1].get<double>(), 1e-8);
    }
    const SegmentMetrics metrics = measureSegment(shape);
    const double flat = result["flat_vp"];
    EXPECT_NEAR(metrics.flatnessMax, flat, 0.05 * flat + 1e-12);
    EXPECT_LT(metrics.angleSumErrorMax, 1.1 * result["angsum_deg"].get<double>() + 1e-11);
    EXPECT_NEAR(metrics.isometryMax, result["iso"].get<double>(),
                0.05 * result["iso"].get<double>() + 1e-11);
    EXPECT_EQ(metrics.rulingCrossingCount(), 0);
    EXPECT_EQ(metrics.focal.violations, 0);
    EXPECT_TRUE(metrics.valid());
}

INSTANTIATE_TEST_SUITE_P(
    Reference, ReferenceStates,
    ::testing::Values(ReferenceState{"flat", 41}, ReferenceState{"flat", 81},
                      ReferenceState{"dome", 41}, ReferenceState{"dome", 81},
                      ReferenceState{"dome", 161}, ReferenceState{"closed", 41},
                      ReferenceState{"closed", 81}, ReferenceState{"closed", 161}),
    [](const auto& paramInfo) {
        return std::string(paramInfo.param.key) + std::to_string(paramInfo.param.n);
    });

TEST(SegmentBuilder, CrossingRulingsAreDetected) {  // test 11
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    const auto crossing = findRulingCrossings(builder.build(test::constantFold(60, 3e-3)));
    EXPECT_EQ(crossing.size(), 12u);  // the prototype's 12 pairs
    for (const RulingCrossing& c : crossing) {
        EXPECT_TRUE(CreasePattern(test::creaseA()).contains(c.location));
    }
    EXPECT_EQ(findRulingCrossings(builder.build(test::constantFold(60, 2e-3))).size(), 0u);
}

// The pruned crossing search (boxes, then which side of a ruling's line the other segment lies
// on) against the exhaustive one (every ruling pair of a side, every non-adjacent crease edge):
// the same crossings in the same order at the same points, on random folds, many invalid.
TEST(SegmentBuilder, CrossingSearchEqualsExhaustiveTest) {
    std::mt19937 random(9);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto crosses = [](const Eigen::Vector2d& p, const Eigen::Vector2d& r, const Eigen::Vector2d& q,
                      const Eigen::Vector2d& s, bool openEnd, Eigen::Vector2d& at) {
        const double denominator = r.x() * s.y() - r.y() * s.x();
        if (std::abs(denominator) < 1e-15) {
            return false;
        }
        const Eigen::Vector2d d = q - p;
        const double t = (d.x() * s.y() - d.y() * s.x()) / denominator;
        const double u = (d.x() * r.y() - d.y() * r.x()) / denominator;
        at = p + t * r;
        return openEnd ? (t > 1e-9 && t <= 1.0 && u >= 0.0 && u <= 1.0)
                       : (t > 1e-9 && t < 1 - 1e-9 && u > 1e-9 && u < 1 - 1e-9);
    };
    std::size_t total = 0;
    int validShapes = 0;
    // Both crease families, coarse to export sampling, folds from near flat to near closed with
    // strong torsion: many invalid shapes (crossings of every kind) and valid ones.
    for (const auto& [spec, samples] :
         {std::pair{test::creaseB(), 81}, std::pair{test::creaseA(), 41},
          std::pair{test::creaseA(), 161}}) {
        const SegmentBuilder builder = test::builderFor(spec, samples);
        for (int trial = 0; trial < 30; ++trial) {
            FoldParameters fold;
            if (trial % 3 == 0) {  // constant fold, no torsion: mostly valid
                fold = test::constantFold(40 + 100 * unit(random), 0.0);
            }
            for (int k = 0; k < 4 && trial % 3 != 0; ++k) {
                fold.foldAngle.push_back((20 + 150 * unit(random)) * kDeg);
                fold.torsion.push_back((unit(random) - 0.5) * 1.2e-2);
            }
            const SegmentShape shape = builder.build(fold);
            // Every pair, in the search's order: side, ruling, later rulings, crease edges.
            std::vector<RulingCrossing> expected;
            const int n = shape.creaseSampleCount;
            for (Side side : {Side::Left, Side::Right}) {
                const auto& rulings = shape.rulings(side);
                for (int i = 0; i < n; ++i) {
                    if (rulings[i].length <= 0.0) {
                        continue;
                    }
                    const Eigen::Vector2d p = shape.vertices2d[i];
                    const Eigen::Vector2d r = rulings[i].length * rulings[i].direction2d;
                    Eigen::Vector2d at;
                    for (int j = i + 1; j < n; ++j) {
                        if (rulings[j].length > 0.0 &&
                            crosses(p, r, shape.vertices2d[j],
                                    rulings[j].length * rulings[j].direction2d, false, at)) {
                            expected.push_back({side, i, j, false, at});
                        }
                    }
                    for (int k = 0; k + 1 < n; ++k) {
                        if (k != i - 1 && k != i &&
                            crosses(p, r, shape.vertices2d[k],
                                    shape.vertices2d[k + 1] - shape.vertices2d[k], true, at)) {
                            expected.push_back({side, i, k, true, at});
                        }
                    }
                }
            }
            const std::vector<RulingCrossing> found = findRulingCrossings(shape);
            ASSERT_EQ(found.size(), expected.size()) << samples << " samples, trial " << trial;
            for (std::size_t c = 0; c < found.size(); ++c) {
                EXPECT_EQ(found[c].side, expected[c].side);
                EXPECT_EQ(found[c].first, expected[c].first);
                EXPECT_EQ(found[c].second, expected[c].second);
                EXPECT_EQ(found[c].withCrease, expected[c].withCrease);
                EXPECT_EQ(found[c].location, expected[c].location);  // the same arithmetic
            }
            total += expected.size();
            validShapes += expected.empty() ? 1 : 0;
        }
    }
    EXPECT_GT(total, 3000u);    // the sample is rich in crossings
    EXPECT_GT(validShapes, 5);  // and has shapes without any
}

// A rulings-only build (no faces) measures its rulings exactly as the full build does.
TEST(SegmentBuilder, RulingsOnlyBuildHasTheSameRulingMeasures) {
    std::mt19937 random(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const auto& [spec, samples] :
         {std::pair{test::creaseB(), 81}, std::pair{test::creaseA(), 161}}) {
        const SegmentBuilder builder = test::builderFor(spec, samples);
        for (int trial = 0; trial < 20; ++trial) {
            FoldParameters fold;
            for (int k = 0; k < 5; ++k) {
                fold.foldAngle.push_back((20 + 150 * unit(random)) * kDeg);
                fold.torsion.push_back((unit(random) - 0.5) * (trial % 2 ? 1.2e-2 : 1e-3));
            }
            BuildOptions options;
            if (trial % 4 == 0) {
                options.flatLimitDirection = fold;  // the flat state, approached along `fold`
                fold = FoldParameters{};
            }
            const SegmentMetrics full = measureRulings(builder.build(fold, options));
            options.rulingsOnly = true;
            SegmentShape partial;
            builder.build(fold, options, partial);
            EXPECT_TRUE(partial.faces.empty());
            const SegmentMetrics rulings = measureRulings(partial);
            ASSERT_EQ(rulings.crossings.size(), full.crossings.size()) << trial;
            for (std::size_t c = 0; c < full.crossings.size(); ++c) {
                EXPECT_EQ(rulings.crossings[c].first, full.crossings[c].first);
                EXPECT_EQ(rulings.crossings[c].second, full.crossings[c].second);
                EXPECT_EQ(rulings.crossings[c].withCrease, full.crossings[c].withCrease);
            }
            EXPECT_EQ(rulings.focal.violations, full.focal.violations);
            EXPECT_EQ(rulings.focal.margin, full.focal.margin);
            EXPECT_EQ(rulings.tangentRulings, full.tangentRulings);
            EXPECT_EQ(rulings.valid(), full.valid());
        }
    }
}

TEST(SegmentBuilder, FocalMarginOfTheFlatLimitMatchesAppendix) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    BuildOptions options;
    options.flatLimitDirection = test::constantFold(90, 3.5e-3);
    const FocalCheck focal = checkFocalDistances(builder.build(FoldParameters{}, options));
    EXPECT_NEAR(focal.margin, 0.065, 0.0015);
    EXPECT_EQ(focal.violations, 0);
}

}  // namespace
}  // namespace rotafold

namespace rotafold {
namespace {

TEST(SegmentEdges, ClassifyEveryEdgeOnce) {
    const SegmentBuilder builder = test::builderFor(test::creaseA(), 81);
    const SegmentShape shape = builder.build(test::referenceFold("closed"));
    const std::vector<SegmentEdge> edges =
        segmentEdges(shape, builder.pattern(), test::referencePose("closed", 81));
    std::set<std::pair<int, int>> seen;
    int central = 0, boundary = 0, paper = 0, leftBoundary = 0;
    for (const SegmentEdge& edge : edges) {
        EXPECT_TRUE(seen.insert({std::min(edge.a, edge.b), std::max(edge.a, edge.b)}).second);
        central += edge.kind == EdgeKind::CentralCrease ? 1 : 0;
        boundary += edge.kind == EdgeKind::BoundaryCrease ? 1 : 0;
        paper += edge.kind == EdgeKind::PaperEdge ? 1 : 0;
        if (edge.kind == EdgeKind::CentralCrease) {
            EXPECT_GT(edge.foldAngle, 119.0 * kDeg);  // valley, ρ ≈ 120…126°
            EXPECT_LT(edge.foldAngle, 127.0 * kDeg);
        }
        if (edge.kind == EdgeKind::BoundaryCrease) {
            EXPECT_GT(std::abs(edge.foldAngle), 170.0 * kDeg);  // folded flat
            EXPECT_NE(edge.outlinePart, LoopLabel::Edge);
            leftBoundary += edge.outlinePart == LoopLabel::LeftBoundary ? 1 : 0;
        }
    }
    EXPECT_EQ(central, 80);
    EXPECT_EQ(boundary, static_cast<int>(shape.leftBoundary.vertices.size() +
                                         shape.rightBoundary.vertices.size()) -
                            2);
    EXPECT_EQ(leftBoundary, static_cast<int>(shape.leftBoundary.vertices.size()) - 1);
    EXPECT_GE(paper, 2);  // the rim, split where the crease ends on it
}

}  // namespace
}  // namespace rotafold
