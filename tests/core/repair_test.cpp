// Make It Fold (repair.h, issue 37): the distance that says which pattern is nearest, the options
// refused with their reason, and a design that closes as it is left as it is. The repair of
// designs that cannot close is judged in the acceptance tests (minutes under the sanitizers).

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "core/test_support.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/project_file.h"
#include "rotafold/repair.h"

namespace rotafold {
namespace {

using test::kDeg;

// Six segments, straight boundary creases, an arc rim (its radius is the boundary length, so it
// does not depend on N), crease A.
CreasePatternSpec arcRimSpec(int segments) {
    CreasePatternSpec spec = test::creaseA();
    spec.segmentCount = segments;
    spec.boundaryCurvature = 0.0;
    spec.rim = RimShape::Arc;
    return spec;
}

TEST(PatternDistance, IsZeroForTheSamePatternAndSymmetric) {
    const CreasePattern a(test::creaseA());
    CreasePatternSpec changed = test::creaseA();
    changed.creaseCurvature = {changed.creaseCurvature.front() * 1.1};
    const CreasePattern b(changed);
    EXPECT_EQ(patternDistance(a, a).rms, 0.0);
    EXPECT_EQ(patternDistance(a, a).max, 0.0);
    const PatternDisplacement ab = patternDistance(a, b);
    const PatternDisplacement ba = patternDistance(b, a);
    EXPECT_GT(ab.rms, 0.1);
    EXPECT_NEAR(ab.rms, ba.rms, 1e-12);
    EXPECT_NEAR(ab.max, ba.max, 1e-12);
    EXPECT_GE(ab.max, ab.rms);
    EXPECT_THROW(patternDistance(a, b, 1), InvalidInputError);
}

// With an arc rim and straight boundary creases, changing N leaves the crease where it is and
// turns each boundary crease about the apex by the change of π/N: its point at fraction f of the
// length Lb moves by the chord 2 f Lb sin(Δ/2), the crease's points not at all.
TEST(PatternDistance, IsTheRMSDisplacementOfTheCreasePointsInMillimetres) {
    const CreasePatternSpec six = arcRimSpec(6);
    const CreasePatternSpec five = arcRimSpec(5);
    const int samples = 33;
    const PatternDisplacement d = patternDistance(CreasePattern(six), CreasePattern(five), samples);
    const double turn = std::numbers::pi / 5.0 - std::numbers::pi / 6.0;
    const double chord = 2.0 * six.boundaryLength * std::sin(turn / 2.0);
    double sum = 0.0;
    for (int k = 0; k < samples; ++k) {
        const double f = k / static_cast<double>(samples - 1);
        sum += (f * chord) * (f * chord);
    }
    // The crease's samples and the boundary's, 2 × 33 points; the crease's do not move.
    EXPECT_NEAR(d.rms, std::sqrt(sum / (2.0 * samples)), 1e-9);
    EXPECT_NEAR(d.max, chord, 1e-9);
}

TEST(Repair, OptionsOutOfRangeAreRefusedWithTheReason) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    struct Bad {
        std::function<void(RepairOptions&)> set;
        std::string reason;
    };
    const std::vector<Bad> bad{
        {[](RepairOptions& o) { o.foldBand = -1.0 * kDeg; }, "fold band"},
        {[](RepairOptions& o) { o.foldBand = 181.0 * kDeg; }, "fold band"},
        {[](RepairOptions& o) { o.foldBand = std::nan(""); }, "fold band"},
        {[](RepairOptions& o) { o.alternatives = 0; }, "alternatives"},
        {[](RepairOptions& o) { o.alternatives = 11; }, "alternatives"},
        {[](RepairOptions& o) { o.evaluationsToClose = 5; }, "evaluations"},
        {[](RepairOptions& o) { o.evaluationsToDrawBack = -1; }, "evaluations"},
        {[](RepairOptions& o) { o.threads = -1; }, "thread"},
        {[](RepairOptions& o) { o.generation.closedStateSearch.runs = 0; }, "closed-state search"},
    };
    for (const Bad& b : bad) {
        RepairOptions options;
        b.set(options);
        try {
            repairDesign(project, options);
            ADD_FAILURE() << "accepted: " << b.reason;
        } catch (const InvalidInputError& error) {
            EXPECT_NE(std::string(error.what()).find(b.reason), std::string::npos) << error.what();
        }
    }
    // A design without a folded final key has no fold to reach.
    Project flat = project;
    flat.keyFrames = {flat.keyFrames.front()};
    EXPECT_THROW(repairDesign(flat, {}), InvalidInputError);
}

// The bundled sphere's final key frame closes: nothing is searched, nothing changed.
TEST(Repair, ADesignThatClosesAsItIsIsLeftAsItIs) {
    const Project project = readProjectFile(test::examplePath("origami-sphere-6.rfold"));
    const Repair repair = repairDesign(project, {});
    EXPECT_TRUE(repair.alreadyCloses);
    EXPECT_TRUE(repair.designState.closes);
    EXPECT_LE(repair.designState.gap, 0.25);
    EXPECT_LE(repair.designState.maxGap, 1.0);
    EXPECT_TRUE(repair.alternatives.empty());
    EXPECT_EQ(repair.evaluations, 1);
    EXPECT_NE(repair.summary().find("already closes"), std::string::npos) << repair.summary();
}

// Cancelled before it starts: it says so and proposes nothing (the workbench then changes
// nothing). Corpus design d19 does not close as it is, so the search would run.
TEST(Repair, ACancelledRepairSaysSoAndProposesNothing) {
    const Project design = makeDesignCorpus(DesignCorpusOptions{})[19].project;
    const std::atomic<bool> cancel{true};
    const Repair repair = repairDesign(design, {}, &cancel);
    EXPECT_TRUE(repair.cancelled);
    EXPECT_FALSE(repair.alreadyCloses);
    EXPECT_TRUE(repair.alternatives.empty());
}

}  // namespace
}  // namespace rotafold
