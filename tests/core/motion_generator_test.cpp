// Whole-motion generation from the flat and final key frames: what it guarantees on every run
// (a valid, editable project, the key-frame limit, no worse than the start, cancel, nothing
// added when nothing is needed). How close it gets is reported by `rotafold-cli optimize-motion`.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include "core/test_support.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"
#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"

namespace rotafold {
namespace {

Project example() {
    return readProjectFile(test::handMadeSpherePath());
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
    // Every step adds a key frame but those that re-optimise a key already there.
    std::size_t added = 0;
    std::string steps;
    for (const MotionGenerationStep& step : result.steps) {
        added += step.why.rfind("refined", 0) == 0 ? 0 : 1;
        steps += std::to_string(step.frame) + " " + step.why + "; ";
    }
    EXPECT_EQ(added - result.removedKeyFrames.size() + 2, result.project.keyFrames.size()) << steps;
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

TEST(MotionGenerator, OneAndTwoThreadsGiveTheSameMotion) {
    DesignCorpusOptions corpusOptions;
    corpusOptions.count = 3;
    Project design = makeDesignCorpus(corpusOptions)[2].project;  // N = 7, naive final key
    design.exportSampling.creaseSamples = 61;                     // a short run
    MotionGenerationOptions options;
    options.maxKeyFrames = 3;
    options.shape.maxEvaluations = 120;
    options.finalGlobalSamples = 8;
    options.threads = 1;
    const MotionGeneration one = generateMotion(design, options);
    options.threads = 2;
    const MotionGeneration two = generateMotion(design, options);
    EXPECT_EQ(one.project, two.project);
    EXPECT_EQ(one.worstMeanGap, two.worstMeanGap);
    EXPECT_EQ(one.worstMaxGap, two.worstMaxGap);
    EXPECT_EQ(one.stop, two.stop);
    EXPECT_EQ(one.finalSearch.substr(0, one.finalSearch.find(" evaluations")),
              two.finalSearch.substr(0, two.finalSearch.find(" evaluations")));
    ASSERT_EQ(one.steps.size(), two.steps.size());
    for (std::size_t k = 0; k < one.steps.size(); ++k) {
        EXPECT_EQ(one.steps[k].frame, two.steps[k].frame);
        EXPECT_EQ(one.steps[k].gapAfter, two.steps[k].gapAfter);
    }
    // The final state was searched from its naive start and closes better than it.
    EXPECT_FALSE(one.finalSearch.empty());
    EXPECT_NE(one.project.keyFrames.back().fold, design.keyFrames.back().fold);
}

TEST(MotionGenerator, AMotionThatMissesNamesTheFramesThatMissWorstFirst) {
    MotionGenerationOptions options;
    options.maxKeyFrames = 2;  // nothing can be added: flat → final interpolated
    options.optimiseFinal = false;
    const MotionGeneration result = generateMotion(example(), options);
    EXPECT_EQ(result.stop, MotionGenerationStop::KeyFrameLimit);
    ASSERT_FALSE(result.misses.empty());
    // Ordered by kind: broken rulings, then collisions, then gaps.
    auto rank = [](const std::string& why) {
        return why == "rulings" ? 3 : why == "collisions" ? 2 : 1;
    };
    for (std::size_t k = 1; k < result.misses.size(); ++k) {
        EXPECT_GE(rank(result.misses[k - 1].why), rank(result.misses[k].why)) << k;
    }
    bool worstListed = false;
    for (const MotionGenerationMiss& miss : result.misses) {
        EXPECT_TRUE(miss.meanGap > options.meanGapTolerance ||
                    miss.maxGap > options.maxGapTolerance || miss.collisionDepth > 0.0 ||
                    miss.why == "rulings")
            << miss.frame;
        worstListed = worstListed || miss.frame == result.worstMeanGapFrame;
    }
    EXPECT_TRUE(worstListed);
    EXPECT_NE(
        result.summary().find("miss, worst: frame " + std::to_string(result.misses.front().frame)),
        std::string::npos)
        << result.summary();
}

TEST(MotionGenerator, TheMaterialGapCanBeWhatTheTolerancesJudge) {
    MotionGenerationOptions options;
    options.maxKeyFrames = 2;  // the interpolated flat → final motion, judged two ways
    options.optimiseFinal = false;
    const MotionGeneration paper = generateMotion(example(), options);
    options.gap = GapDefinition::Material;
    const MotionGeneration material = generateMotion(example(), options);
    EXPECT_EQ(material.gap, GapDefinition::Material);
    EXPECT_EQ(material.project, paper.project);  // nothing added: the same frames

    // Measured independently: the judged gap is the material one, never below the paper's.
    MotionEvaluator evaluator;
    MotionEvaluationOptions evaluation;
    evaluation.sampling = material.project.exportSampling;
    evaluator.evaluate(material.project, evaluation);
    double worstMaterial = 0.0, worstPaper = 0.0;
    for (const FrameResult& frame : evaluator.frames()) {
        worstMaterial = std::max(worstMaterial, frame.evaluation.materialGap.mean);
        worstPaper = std::max(worstPaper, frame.evaluation.gap.mean);
    }
    EXPECT_NEAR(material.worstMeanGap, worstMaterial, 1e-9);
    EXPECT_NEAR(paper.worstMeanGap, worstPaper, 1e-9);
    EXPECT_GT(material.worstMeanGap, paper.worstMeanGap);
    EXPECT_GE(material.misses.size(), paper.misses.size());
    EXPECT_NE(material.summary().find("worst mean material gap"), std::string::npos)
        << material.summary();
}

TEST(MotionGenerator, CollisionsAreJudgedAtTheProjectsPaperThicknessUnlessOverridden) {
    MotionGenerationOptions options;
    options.maxKeyFrames = 2;
    options.optimiseFinal = false;
    Project thin = example();
    thin.motion.paperThickness = 0.0;
    Project thick = example();
    thick.motion.paperThickness = 5.0;  // deeper than anything the hand-made motion reaches
    const MotionGeneration onThin = generateMotion(thin, options);
    const MotionGeneration onThick = generateMotion(thick, options);
    EXPECT_GT(onThin.collidingFrames, 0);
    EXPECT_EQ(onThick.collidingFrames, 0);
    EXPECT_EQ(onThick.project.motion.paperThickness, 5.0);  // the project keeps its own
    options.contactTolerance = 0.0;                         // an explicit tolerance wins
    EXPECT_EQ(generateMotion(thick, options).collidingFrames, onThin.collidingFrames);
}

TEST(MotionGenerator, RefusesBadOptions) {
    MotionGenerationOptions options;
    options.meanGapTolerance = 0.0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.maxKeyFrames = 1;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.finalLocalStarts = 0;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.finalMeanFoldTolerance = -0.1;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.threads = -1;
    EXPECT_THROW(options.validate(), InvalidInputError);
    options = {};
    options.contactTolerance = -0.1;
    EXPECT_THROW(options.validate(), InvalidInputError);
    Project single = example();
    single.keyFrames.resize(1);
    EXPECT_THROW(generateMotion(single, {}), InvalidInputError);
}

}  // namespace
}  // namespace rotafold
