#include "rotafold/motion_generator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics.h"
#include "rotafold/motion.h"

namespace rotafold {

namespace {

using Clock = std::chrono::steady_clock;

// How far a frame is from acceptable, and why; 0 when it is acceptable.
struct Violation {
    double severity = 0.0;
    std::string why;
};

Violation violation(const FrameResult& frame, const MotionGenerationOptions& options) {
    const FrameEvaluation& e = frame.evaluation;
    // Broken rulings and collisions first: no gap makes up for them.
    if (!frame.valid()) {
        return {1000.0 + e.metrics.rulingCrossingCount(), "rulings"};
    }
    if (!e.collisions.empty()) {
        return {100.0 + e.collisions.maxDepth, "collisions"};
    }
    const double mean = e.gap.mean / options.meanGapTolerance;
    const double max = e.gap.max / options.maxGapTolerance;
    if (mean <= 1.0 && max <= 1.0) {
        return {};
    }
    return mean >= max ? Violation{mean, "gap"} : Violation{max, "max gap"};
}

}  // namespace

void MotionGenerationOptions::validate() const {
    if (!(meanGapTolerance > 0.0 && maxGapTolerance > 0.0 && std::isfinite(meanGapTolerance) &&
          std::isfinite(maxGapTolerance))) {
        throw InvalidInputError("the gap tolerances must be positive millimetres");
    }
    if (maxKeyFrames < 2) {
        throw InvalidInputError("a motion needs at least 2 key frames (flat and final)");
    }
    if (!(contactTolerance >= 0.0 && std::isfinite(contactTolerance))) {
        throw InvalidInputError("the contact tolerance must be 0 mm or more");
    }
    shape.validate();
}

std::string toString(MotionGenerationStop stop) {
    switch (stop) {
        case MotionGenerationStop::WithinTolerance:
            return "every frame within tolerance";
        case MotionGenerationStop::KeyFrameLimit:
            return "key-frame limit reached";
        case MotionGenerationStop::NoProgress:
            return "no progress on the worst frame";
        case MotionGenerationStop::Cancelled:
            return "cancelled";
    }
    return "every frame within tolerance";
}

std::string MotionGeneration::summary() const {
    std::ostringstream out;
    out.precision(4);
    out << project.keyFrames.size() << " key frames (" << steps.size() << " added, "
        << removedKeyFrames.size() << " removed again); worst mean gap " << worstMeanGap
        << " mm (frame " << worstMeanGapFrame << "), worst max gap " << worstMaxGap << " mm, "
        << invalidFrames << " invalid and " << collidingFrames << " colliding frame(s); " << seconds
        << " s; " << toString(stop);
    return out.str();
}

MotionGeneration generateMotion(const Project& project, const MotionGenerationOptions& options,
                                const std::atomic<bool>* cancel,
                                const std::function<void(const std::string&)>& report) {
    options.validate();
    project.validate();
    if (project.keyFrames.size() < 2) {
        throw InvalidInputError("the motion needs its flat and its final key frame to start from");
    }
    const auto began = Clock::now();
    auto say = [&](const std::string& stage) {
        if (report) {
            report(stage);
        }
    };
    auto cancelled = [&] { return cancel && cancel->load(); };
    MotionGeneration result;
    Project& motion = result.project;
    motion = project;
    if (options.fromFlatAndFinal) {
        motion.keyFrames = {project.keyFrames.front(), project.keyFrames.back()};
    }
    motion.motion.optimisePoseEveryFrame = true;
    const SegmentBuilder search = makeBuilder(motion, motion.editSampling);
    const SegmentBuilder verification = makeBuilder(motion, motion.exportSampling);
    const SegmentBuilder* verify = options.verifyAtExportSampling ? &verification : nullptr;
    // Progress in parts of a thousand per key search.
    constexpr int kPart = 1000;
    const int total = kPart * std::max(1, options.maxKeyFrames - 1);
    int searchesDone = 0;
    ShapeOptimizerOptions shapeOptions = options.shape;
    if (options.progress) {
        shapeOptions.progress = [&](int evaluations, int maxEvaluations) {
            const int done = searchesDone * kPart + kPart * evaluations / std::max(1, maxEvaluations);
            options.progress(std::min(done, total - 1), total);
        };
    }
    shapeOptions.collisions.contactTolerance = options.contactTolerance;
    shapeOptions.pose.gapSamples = motion.editSampling.gapSamples;  // as the frames are measured

    if (options.optimiseFinal && !motion.keyFrames.back().fold.isFlat()) {
        say("optimising the final key frame");
        KeyFrame& last = motion.keyFrames.back();
        const ShapeOptimization final =
            optimiseShape(search, last.fold, last.pose, shapeOptions, cancel, verify);
        ++searchesDone;
        if (final.stopReason != ShapeStopReason::NoImprovement &&
            final.stopReason != ShapeStopReason::Cancelled) {
            result.steps.push_back({last.frame, final.gapBefore, final.gapAfter, "final"});
            last.fold = final.fold;
            last.pose = final.pose;
        }
    }

    MotionEvaluationOptions evaluation;
    // Every frame is judged at the sampling the motion is exported at when the keys are verified
    // there: coarse meshes miss collisions between faces that the fine one has.
    evaluation.sampling = options.verifyAtExportSampling ? motion.exportSampling : motion.editSampling;
    evaluation.collisions.contactTolerance = options.contactTolerance;
    auto worstFrame = [&](const MotionEvaluator& evaluator, Violation& worst) {
        int frame = -1;
        worst = {};
        for (int f = 0; f < motion.motion.frameCount; ++f) {
            const FrameResult& r = evaluator.frames()[f];
            if (r.state.keyIndex >= 0) {
                continue;  // a key frame is what it is; its neighbours are what can change
            }
            const Violation v = violation(r, options);
            if (v.severity > worst.severity) {
                worst = v;
                frame = f;
            }
        }
        return frame;
    };
    // How far the whole motion is from acceptable: the sum of its frames' severities (an invalid
    // frame outweighs any number of colliding ones, a colliding one any gap).
    auto score = [&](const MotionEvaluator& evaluator) {
        double sum = 0.0;
        for (const FrameResult& r : evaluator.frames()) {
            sum += violation(r, options).severity;
        }
        return sum;
    };
    auto acceptable = [&](const Project& candidate) {
        MotionEvaluator evaluator;
        evaluator.evaluate(candidate, evaluation, cancel);
        for (const FrameResult& r : evaluator.frames()) {
            if (violation(r, options).severity > 0.0) {
                return false;
            }
        }
        return true;
    };

    // At the key-frame limit an added key that no longer helps (later keys took over its work)
    // is removed to make room for one where it is needed; the best motion seen is kept, and the
    // number of such exchanges is bounded.
    Project best = motion;
    double bestScore = std::numeric_limits<double>::infinity();
    std::vector<MotionGenerationStep> bestSteps;
    int exchanges = 0;
    double scoreAtLastExchange = std::numeric_limits<double>::infinity();
    int lastAddedFrame = -1;
    auto freeOneKey = [&](double current) {
        std::size_t chosen = 0;
        double chosenScore = current;
        for (std::size_t k = 1; k + 1 < motion.keyFrames.size() && !cancelled(); ++k) {
            if (motion.keyFrames[k].frame == lastAddedFrame) {
                continue;  // it was just added where it was needed most
            }
            Project without = motion;
            without.keyFrames.erase(without.keyFrames.begin() + static_cast<std::ptrdiff_t>(k));
            MotionEvaluator evaluator;
            evaluator.evaluate(without, evaluation, cancel);
            const double value = score(evaluator);
            if (value <= chosenScore) {
                chosen = k;
                chosenScore = value;
            }
        }
        if (chosen == 0 || cancelled()) {
            return false;
        }
        say("key frame " + motion.keyFrames[chosen].name + " is no longer needed: removed");
        result.removedKeyFrames.push_back(motion.keyFrames[chosen].frame);
        motion.keyFrames.erase(motion.keyFrames.begin() + static_cast<std::ptrdiff_t>(chosen));
        return true;
    };

    result.stop = MotionGenerationStop::WithinTolerance;
    for (;;) {
        if (cancelled()) {
            result.stop = MotionGenerationStop::Cancelled;
            break;
        }
        MotionEvaluator evaluator;
        evaluator.evaluate(motion, evaluation, cancel);
        const double current = score(evaluator);
        if (current < bestScore) {
            best = motion;
            bestScore = current;
            bestSteps = result.steps;
        }
        Violation worst;
        const int frame = worstFrame(evaluator, worst);
        if (frame < 0) {
            break;
        }
        if (static_cast<int>(motion.keyFrames.size()) >= options.maxKeyFrames) {
            // An exchange must pay off: the next one only after the best motion improved.
            if (exchanges < options.maxKeyFrames && bestScore < scoreAtLastExchange &&
                freeOneKey(current)) {
                ++exchanges;
                scoreAtLastExchange = bestScore;
                continue;
            }
            result.stop = MotionGenerationStop::KeyFrameLimit;
            break;
        }
        // Continuation: the new key starts from what its neighbouring solutions interpolate.
        const FrameResult& start = evaluator.frames()[frame];
        std::ostringstream stage;
        stage << "key frame " << motion.keyFrames.size() + 1 << ": frame " << frame << " ("
              << worst.why << ")";
        say(stage.str());
        // The frames between the new key and its neighbours are interpolated from it: their
        // rulings must stay valid too (keys optimised onto their own constraints otherwise
        // leave invalid frames between them), at the sampling the frames are judged at.
        const int after = motion.keyFrameInsertionIndex(frame);
        const KeyFrame& previous = motion.keyFrames[after - 1];
        const KeyFrame& next = motion.keyFrames[after];
        ShapeOptimizerOptions keyOptions = shapeOptions;
        SegmentShape between;
        keyOptions.candidatePenalty = [&](const FoldParameters& candidate) {
            constexpr int kMaxSamples = 12;  // frames checked per side
            double penalty = 0.0;
            auto check = [&](const FoldParameters& fold, const BuildOptions& build) {
                try {
                    (verify ? *verify : search).build(fold, build, between);
                } catch (const Error&) {
                    penalty += 5.0;
                    return;
                }
                const SegmentMetrics metrics = measureSegment(between);
                if (!metrics.valid()) {
                    penalty += 5.0 + 0.1 * metrics.rulingCrossingCount();
                }
            };
            for (const KeyFrame* neighbour : {&previous, &next}) {
                if (neighbour->fold.foldAngle.size() != candidate.foldAngle.size() ||
                    neighbour->fold.torsion.size() != candidate.torsion.size()) {
                    continue;
                }
                // The frames in between as the linear interpolation makes them (every one, or
                // evenly spaced ones on a long interval).
                const int span = std::abs(neighbour->frame - frame);
                const int samples = std::min(span - 1, kMaxSamples);
                for (int k = 1; k <= samples; ++k) {
                    const double t = static_cast<double>(k) / (samples + 1);
                    FoldParameters mixed = candidate;
                    for (std::size_t j = 0; j < mixed.foldAngle.size(); ++j) {
                        mixed.foldAngle[j] =
                            (1.0 - t) * candidate.foldAngle[j] + t * neighbour->fold.foldAngle[j];
                    }
                    for (std::size_t j = 0; j < mixed.torsion.size(); ++j) {
                        mixed.torsion[j] =
                            (1.0 - t) * candidate.torsion[j] + t * neighbour->fold.torsion[j];
                    }
                    check(mixed, {});
                }
                if (neighbour->fold.isFlat()) {
                    // The flat key's rulings are the limit along the path towards this key
                    // (§2.3): the candidate sets them.
                    BuildOptions limit;
                    limit.flatLimitDirection = candidate;
                    check(neighbour->fold, limit);
                }
            }
            return penalty;
        };
        const ShapeOptimization shape =
            optimiseShape(search, start.state.fold, start.pose, keyOptions, cancel, verify);
        ++searchesDone;
        if (shape.stopReason == ShapeStopReason::Cancelled) {
            result.stop = MotionGenerationStop::Cancelled;
            break;
        }
        KeyFrame key;
        key.name = "frame " + std::to_string(frame);
        key.frame = frame;
        key.fold = shape.fold;
        key.pose = shape.pose;
        motion.keyFrames.insert(motion.keyFrames.begin() + motion.keyFrameInsertionIndex(frame),
                                key);
        lastAddedFrame = frame;
        result.steps.push_back({frame, start.evaluation.gap.mean, shape.gapAfter, worst.why});
        if (shape.stopReason == ShapeStopReason::NoImprovement && worst.why != "gap" &&
            worst.why != "max gap") {
            // Even as a key frame of its own the frame stays broken: more keys will not help.
            result.stop = MotionGenerationStop::NoProgress;
            break;
        }
    }

    if (result.stop != MotionGenerationStop::WithinTolerance && result.stop !=
        MotionGenerationStop::Cancelled) {
        motion = best;  // the exchanges may have ended on a worse motion
        result.steps = bestSteps;
    }

    // Fewer key frames: drop each added one whose absence keeps every frame acceptable.
    if (result.stop == MotionGenerationStop::WithinTolerance) {
        for (std::size_t k = 1; k + 1 < motion.keyFrames.size() && !cancelled();) {
            Project without = motion;
            without.keyFrames.erase(without.keyFrames.begin() + static_cast<std::ptrdiff_t>(k));
            say("trying without key frame " + motion.keyFrames[k].name);
            if (acceptable(without)) {
                result.removedKeyFrames.push_back(motion.keyFrames[k].frame);
                motion = std::move(without);
            } else {
                ++k;
            }
        }
    }

    // The result, measured: key frames included (an optimised key may still miss the
    // tolerance, and then the motion does too).
    MotionEvaluator evaluator;
    evaluator.evaluate(motion, evaluation);
    bool withinTolerance = true;
    for (int f = 0; f < motion.motion.frameCount; ++f) {
        const FrameResult& r = evaluator.frames()[f];
        withinTolerance = withinTolerance && violation(r, options).severity == 0.0;
        if (r.evaluation.gap.mean > result.worstMeanGap) {
            result.worstMeanGap = r.evaluation.gap.mean;
            result.worstMeanGapFrame = f;
        }
        result.worstMaxGap = std::max(result.worstMaxGap, r.evaluation.gap.max);
        result.invalidFrames += r.valid() ? 0 : 1;
        result.collidingFrames += r.evaluation.collisions.empty() ? 0 : 1;
    }
    if (!withinTolerance && result.stop == MotionGenerationStop::WithinTolerance) {
        result.stop = MotionGenerationStop::NoProgress;
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - began).count();
    if (options.progress) {
        options.progress(total, total);
    }
    return result;
}

}  // namespace rotafold
