// Designing a key frame by its rulings (MATH.md §1.9, §7): the rulings of a fold at its control
// points, the fit that finds the fold back from them, its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>

#include "core/test_support.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/metrics.h"
#include "rotafold/project_file.h"
#include "rotafold/ruling_design.h"

namespace rotafold {
namespace {

using test::kDeg;

// A SplitMix64 stream mapped to [0, 1): portable draws (the corpus' own generator is private).
class Draws {
public:
    explicit Draws(std::uint64_t seed) : m_state(seed) {}
    double next() {
        std::uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    }
    double between(double low, double high) { return low + (high - low) * next(); }

private:
    std::uint64_t m_state;
};

double maxDistance(const SegmentShape& a, const SegmentShape& b) {
    EXPECT_EQ(a.vertices3d.size(), b.vertices3d.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < a.vertices3d.size() && k < b.vertices3d.size(); ++k) {
        worst = std::max(worst, (a.vertices3d[k] - b.vertices3d[k]).norm());
    }
    return worst;
}

TEST(RulingDesign, RulingsOfAFoldAreTheBuildersAtTheSameArcLength) {
    const SegmentBuilder builder = test::builderFor(test::creaseB(), 161);
    const SegmentShape shape = builder.build(test::foldC());
    // 161 samples and 5 or 41 ruling control points share arc lengths every 40 or 4 samples.
    for (int count : {5, 41}) {
        const RulingParameters rulings = rulingsOfFold(builder.pattern(), test::foldC(), count);
        ASSERT_EQ(rulings.leftAngle.size(), static_cast<std::size_t>(count));
        const int stride = 160 / (count - 1);
        for (int i = 0; i < count; ++i) {
            EXPECT_NEAR(rulings.leftAngle[i], shape.rulingsLeft[i * stride].angle(), 1e-12);
            EXPECT_NEAR(rulings.rightAngle[i], shape.rulingsRight[i * stride].angle(), 1e-12);
        }
        EXPECT_DOUBLE_EQ(rulings.foldAngleAtStart, test::foldC().foldAngle[0]);
    }
}

TEST(RulingDesign, AFlatFoldHasTheLimitRulingsOfItsDirection) {
    const CreasePattern pattern(test::creaseB());
    const FoldParameters flat = test::constantFold(0.0, 0.0);
    const RulingParameters none = rulingsOfFold(pattern, flat, 5);
    for (double beta : none.leftAngle) {
        EXPECT_DOUBLE_EQ(beta, 0.5 * std::numbers::pi);
    }
    const SegmentBuilder builder = test::builderFor(test::creaseB(), 161);
    BuildOptions options;
    options.flatLimitDirection = test::foldC();
    const SegmentShape shape = builder.build(flat, options);
    const RulingParameters limit = rulingsOfFold(pattern, flat, 5, test::foldC());
    for (int i = 0; i < 5; ++i) {
        EXPECT_NEAR(limit.leftAngle[i], shape.rulingsLeft[i * 40].angle(), 1e-12);
        EXPECT_NEAR(limit.rightAngle[i], shape.rulingsRight[i * 40].angle(), 1e-12);
    }
}

// The round trip, over a seeded corpus of designs (patterns of every kind) and random
// valid key frames on them, not only the bundled examples: the rulings of a key frame at its
// control points, fitted from a different fold, give back its fold angle and torsion within
// 1e-6 rad and 1e-8 /mm, and the mesh within 1e-6 mm.
TEST(RulingDesign, TheRulingsOfAValidKeyFrameGiveItsFoldBack) {
    DesignCorpusOptions corpusOptions;
    corpusOptions.seed = 21;
    corpusOptions.count = 12;
    Draws draws(2112);
    int tested = 0, invalid = 0;
    double worstFold = 0.0, worstTorsion = 0.0, worstMesh = 0.0;
    for (const CorpusDesign& design : makeDesignCorpus(corpusOptions)) {
        const CreasePattern pattern(design.project.pattern);
        const SegmentBuilder builder(pattern, test::samplingWith(161));
        for (int attempt = 0; attempt < 6; ++attempt) {
            const int controlValues = attempt % 2 == 0 ? 5 : 3;
            FoldParameters fold;
            fold.foldAngle.clear();
            fold.torsion.clear();
            // Smooth folds as designers make them: a ramp with small wobbles in both.
            const double base = draws.between(60.0, 140.0) * kDeg;
            const double ramp = draws.between(-6.0, 6.0) * kDeg;
            // Torsion as a share of κ2D tan α: cot β = τ/(κ2D tan α) within ±0.5 (β 63°…117°).
            const double k = pattern.creaseCurvature().value(0.5 * pattern.creaseLength()) *
                             std::tan(0.5 * base);
            const double share = draws.between(-0.5, 0.5), shareRamp = draws.between(-0.1, 0.1);
            for (int j = 0; j < controlValues; ++j) {
                fold.foldAngle.push_back(base + ramp * j + draws.between(-1.5, 1.5) * kDeg);
                fold.torsion.push_back(k * (share + shareRamp * j + draws.between(-0.05, 0.05)));
            }
            const SegmentShape shape = builder.build(fold);
            const SegmentMetrics metrics = measureSegment(shape);
            if (!metrics.valid()) {
                ++invalid;
                continue;  // only valid key frames are in the claim
            }
            // The default ruling control points (2M − 1: at the fold's control points and
            // halfway between) and a finer, unaligned set.
            const int points = attempt < 4 ? 2 * controlValues - 1 : 2 * controlValues + 1;
            const RulingParameters rulings = rulingsOfFold(pattern, fold, points);
            // Start from another fold with the same anchor: the fit must find this one.
            FoldParameters other = fold;
            for (std::size_t j = 1; j < other.foldAngle.size(); ++j) {
                other.foldAngle[j] += 4.0 * kDeg;
                other.torsion[j] *= 0.5;
            }
            const RulingFit fit = fitFoldToRulings(pattern, rulings, other);
            for (int j = 0; j < controlValues; ++j) {
                worstFold =
                    std::max(worstFold, std::abs(fit.fold.foldAngle[j] - fold.foldAngle[j]));
                worstTorsion =
                    std::max(worstTorsion, std::abs(fit.fold.torsion[j] - fold.torsion[j]));
            }
            worstMesh = std::max(worstMesh, maxDistance(builder.build(fit.fold), shape));
            EXPECT_LT(fit.worstDeviation, 1e-9) << design.name;
            ++tested;
        }
    }
    EXPECT_GE(tested, 30) << invalid << " drawn key frames were invalid";
    EXPECT_LT(worstFold, 1e-6);
    EXPECT_LT(worstTorsion, 1e-8);
    EXPECT_LT(worstMesh, 1e-6);
    std::ostringstream worst;
    worst << "fold " << worstFold << " rad, torsion " << worstTorsion << " /mm, mesh " << worstMesh
          << " mm over " << tested << " key frames";
    RecordProperty("worst", worst.str());
}

TEST(RulingDesign, AConsistentStartIsKeptExactly) {
    const CreasePattern pattern(test::creaseB());
    const RulingParameters rulings = rulingsOfFold(pattern, test::foldC(), 5);
    const RulingFit fit = fitFoldToRulings(pattern, rulings, test::foldC());
    EXPECT_EQ(fit.fold, test::foldC());
    EXPECT_EQ(fit.iterations, 0);
}

TEST(RulingDesign, ADraggedHandleIsMetAndTheRestFollowsAsCloseAsTheFoldAllows) {
    Project sphere = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    const CreasePattern pattern(sphere.pattern);
    const KeyFrame& key = sphere.keyFrames[1];
    RulingParameters design = rulingsOfFold(pattern, key.fold, 5);
    design.leftAngle[2] += 5.0 * kDeg;
    RulingFitOptions options;
    options.emphasised = RulingHandle{2, Side::Left};
    const RulingFit fit = fitFoldToRulings(pattern, design, key.fold, options);
    EXPECT_NEAR(fit.achieved.leftAngle[2], design.leftAngle[2], 0.01 * kDeg);
    EXPECT_DOUBLE_EQ(fit.fold.foldAngle[0], key.fold.foldAngle[0]);  // the anchor stays
    // Five control values cannot make every ruling independent: the others move, but boundedly.
    EXPECT_LT(fit.worstDeviation, 5.0 * kDeg);
    EXPECT_GT(fit.worstDeviation, 0.0);
}

TEST(RulingDesign, RulingsThatFoldThroughThePaperAreRefusedWithTheReason) {
    const CreasePattern pattern(test::creaseB());
    RulingParameters design;
    design.leftAngle = {20 * kDeg, 20 * kDeg, 20 * kDeg};
    design.rightAngle = {160 * kDeg, 160 * kDeg, 160 * kDeg};
    design.foldAngleAtStart = 170 * kDeg;
    try {
        fitFoldToRulings(pattern, design, test::foldC());
        FAIL() << "infeasible rulings were accepted";
    } catch (const GeometryError& error) {
        EXPECT_NE(std::string(error.what()).find("180°"), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("sin α"), std::string::npos) << error.what();
    }
}

TEST(RulingDesign, BadDesignsAreRefusedNamingTheValue) {
    const CreasePattern pattern(test::creaseB());
    RulingParameters design = rulingsOfFold(pattern, test::foldC(), 5);
    design.rightAngle[3] = 1.0 * kDeg;
    try {
        fitFoldToRulings(pattern, design, test::foldC());
        FAIL();
    } catch (const InvalidInputError& error) {
        EXPECT_NE(std::string(error.what()).find("right ruling 4"), std::string::npos)
            << error.what();
    }
    design = rulingsOfFold(pattern, test::foldC(), 5);
    design.leftAngle.pop_back();
    EXPECT_THROW(fitFoldToRulings(pattern, design, test::foldC()), InvalidInputError);
    design = rulingsOfFold(pattern, test::foldC(), 5);
    design.foldAngleAtStart = 0.0;
    EXPECT_THROW(fitFoldToRulings(pattern, design, test::foldC()), InvalidInputError);
}

TEST(RulingDesign, ResamplingKeepsTheDesignAtSharedPoints) {
    const CreasePattern pattern(test::creaseB());
    const RulingParameters five = rulingsOfFold(pattern, test::foldC(), 5);
    const RulingParameters nine = resampleRulings(five, 9);
    for (int i = 0; i < 5; ++i) {
        EXPECT_DOUBLE_EQ(nine.leftAngle[2 * i], five.leftAngle[i]);
        EXPECT_DOUBLE_EQ(nine.rightAngle[2 * i], five.rightAngle[i]);
    }
    const RulingParameters back = resampleRulings(nine, 5);
    for (int i = 0; i < 5; ++i) {
        EXPECT_NEAR(back.leftAngle[i], five.leftAngle[i], 1e-15);
        EXPECT_NEAR(back.rightAngle[i], five.rightAngle[i], 1e-15);
    }
}

}  // namespace
}  // namespace rotafold
