#include "rotafold/motion_generator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics.h"
#include "rotafold/motion.h"
#include "rotafold/parallel.h"
#include "rotafold/pose_optimizer.h"

namespace rotafold {

namespace {

using Clock = std::chrono::steady_clock;

// Closing levels (nearest the design's fold first) searched from before the final state is given
// up: each costs a final-state search.
constexpr int kMaxClosingLevelsTried = 3;

// How far a frame is from acceptable, and why; severity 0 when it is acceptable. The severity
// is in units of "one tolerance": a gap at twice its tolerance and a penetration twice the
// contact tolerance deep weigh the same in the motion's score. `priority` orders which frame is
// repaired first: broken rulings, then collisions, then gaps (no gap makes up for them).
struct Violation {
    int priority = 0;
    double severity = 0.0;
    std::string why;

    bool worseThan(const Violation& other) const {
        return priority != other.priority ? priority > other.priority : severity > other.severity;
    }
};

double meanOf(const std::vector<double>& values) {
    double sum = 0.0;
    for (double v : values) {
        sum += v;
    }
    return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

// The gap the tolerances judge: the paper's metric or the material gap (the option).
const GapMetrics& judgedGap(const FrameEvaluation& e, const MotionGenerationOptions& options) {
    return options.gap == GapDefinition::Material ? e.materialGap : e.gap;
}

Violation violation(const FrameResult& frame, const MotionGenerationOptions& options) {
    const FrameEvaluation& e = frame.evaluation;
    if (!frame.valid()) {
        return {3, 10.0 + 0.1 * e.metrics.rulingCrossingCount(), "rulings"};
    }
    if (!e.collisions.empty()) {
        const double contact = options.contactTolerance.value_or(0.0);
        const double depth =
            contact > 0.0 ? e.collisions.maxDepth / contact : 1.0 + e.collisions.maxDepth;
        return {2, 1.0 + depth, "collisions"};
    }
    const GapMetrics& gap = judgedGap(e, options);
    const double mean = gap.mean / options.meanGapTolerance;
    const double max = gap.max / options.maxGapTolerance;
    if (mean <= 1.0 && max <= 1.0) {
        return {};
    }
    return mean >= max ? Violation{1, mean, "gap"} : Violation{1, max, "max gap"};
}

// The frame of key `k` of `motion` and its neighbours, interpolated in `without` (`motion` with
// key k removed): where a removal is judged first (two rounds of the two cores).
std::vector<int> framesAroundRemovedKey(const Project& motion, const Project& without,
                                        std::size_t k) {
    std::vector<int> frames;
    const int at = motion.keyFrames[k].frame;
    for (int f = at - 1; f <= at + 1; ++f) {
        if (f > without.keyFrames[k - 1].frame && f < without.keyFrames[k].frame) {
            frames.push_back(f);
        }
    }
    return frames;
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
    if (contactTolerance && !(*contactTolerance >= 0.0 && std::isfinite(*contactTolerance))) {
        throw InvalidInputError("the contact tolerance must be 0 mm or more");
    }
    if (finalGlobalSamples < 0 || keyGlobalSamples < 0 || finalLocalStarts < 1 ||
        keyLocalStarts < 1 || finalGlobalSamples > 100000 || keyGlobalSamples > 100000 ||
        finalLocalStarts > 1000 || keyLocalStarts > 1000) {
        throw InvalidInputError(
            "the shape searches need 0 or more start samples and at least 1 local search");
    }
    if (!(std::isfinite(finalMeanFoldTolerance) && finalMeanFoldTolerance >= 0.0 &&
          finalMeanFoldTolerance < 0.5 * 3.14159265358979323846)) {
        throw InvalidInputError("the final state's mean-fold tolerance must be between 0° and 90°");
    }
    if (maxControlValues < 0 || maxControlValues > 1000 || threads < 0) {
        throw InvalidInputError(
            "the control values must be at most 1000 and the threads 0 (one per core) or more");
    }
    shape.validate();
    seamClosure.validate();
}

std::string toString(MotionGenerationStop stop) {
    switch (stop) {
        case MotionGenerationStop::WithinTolerance:
            return "every frame within tolerance";
        case MotionGenerationStop::KeyFrameLimit:
            return "key-frame limit reached";
        case MotionGenerationStop::NoProgress:
            return "no progress on the worst frame";
        case MotionGenerationStop::FinalStateOpen:
            return "the final state does not close";
        case MotionGenerationStop::Cancelled:
            return "cancelled";
    }
    return "every frame within tolerance";
}

std::string MotionGeneration::summary() const {
    std::ostringstream out;
    out.precision(4);
    const char* judged = gap == GapDefinition::Material ? "material gap " : "gap ";
    out << project.keyFrames.size() << " key frames (" << steps.size() << " added, "
        << removedKeyFrames.size() << " removed again); worst mean " << judged << worstMeanGap
        << " mm (frame " << worstMeanGapFrame << "), worst max " << judged << worstMaxGap << " mm, "
        << invalidFrames << " invalid and " << collidingFrames << " colliding frame(s); " << seconds
        << " s; " << toString(stop);
    if (!misses.empty()) {
        out << "; " << misses.size() << " frame(s) miss, worst: frame " << misses.front().frame
            << " (" << misses.front().why << ": mean " << misses.front().meanGap << " mm, max "
            << misses.front().maxGap << " mm";
        if (misses.front().collisionDepth > 0.0) {
            out << ", " << misses.front().collisionDepth << " mm deep";
        }
        out << ")";
    }
    if (finalFoldMoved) {
        out << "; the final key frame folded to a mean fold of " << formatDegrees(finalMeanFold)
            << " (asked " << formatDegrees(askedFinalMeanFold) << "), where its seam closes";
    } else if (!seamClosure.empty()) {
        out << "; " << seamClosure;
    }
    return out.str();
}

MotionGeneration generateMotion(const Project& project, const MotionGenerationOptions& requested,
                                const std::atomic<bool>* cancel,
                                const std::function<void(const std::string&)>& report) {
    requested.validate();
    project.validate();
    MotionGenerationOptions options = requested;
    options.contactTolerance = requested.contactTolerance.value_or(project.motion.paperThickness);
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
    result.gap = options.gap;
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
            const int done =
                searchesDone * kPart + kPart * evaluations / std::max(1, maxEvaluations);
            options.progress(std::min(done, total - 1), total);
        };
    }
    shapeOptions.collisions.contactTolerance = *options.contactTolerance;
    shapeOptions.pose.definition = options.gap;
    shapeOptions.pose.gapSamples = motion.editSampling.gapSamples;  // as the frames are measured

    MotionEvaluationOptions evaluation;
    // Every frame is judged at the sampling the motion is exported at when the keys are verified
    // there: coarse meshes miss collisions between faces that the fine one has.
    evaluation.sampling =
        options.verifyAtExportSampling ? motion.exportSampling : motion.editSampling;
    evaluation.contactTolerance = options.contactTolerance;
    evaluation.threads = options.threads;
    auto worstFrame = [&](const MotionEvaluator& evaluator, Violation& worst) {
        int frame = -1;
        worst = {};
        for (int f = 0; f < motion.motion.frameCount; ++f) {
            const FrameResult& r = evaluator.frames()[f];
            if (r.state.keyIndex >= 0) {
                continue;  // a key frame is what it is; its neighbours are what can change
            }
            const Violation v = violation(r, options);
            if (v.severity > 0.0 && v.worseThan(worst)) {
                worst = v;
                frame = f;
            }
        }
        return frame;
    };
    // How far the whole motion is from acceptable: the sum of its frames' severities.
    auto score = [&](const MotionEvaluator& evaluator) {
        double sum = 0.0;
        for (const FrameResult& r : evaluator.frames()) {
            sum += violation(r, options).severity;
        }
        return sum;
    };
    // Two evaluators that keep their frames between calls: `main` follows the motion, `scratch`
    // the candidates tried against it. An evaluator recomputes only the frames whose inputs
    // changed since its last call (those up to the keys around an edit), with results equal to a
    // full evaluation's, so a key added or removed costs its interval, not the whole motion.
    MotionEvaluator main, scratch;
    // A candidate's frames `first` alone, evaluated before the others (where a removed key
    // was: most removals fail there, and then the rest need not be evaluated): the sum of their
    // severities, a lower bound of the candidate's score.
    auto severityOfFirst = [&](const Project& candidate, const std::vector<int>& first) {
        if (first.empty()) {
            return 0.0;
        }
        MotionEvaluationOptions firstOnly = evaluation;
        firstOnly.onlyFrames = first;
        scratch.evaluate(candidate, firstOnly, cancel);
        double sum = 0.0;
        for (const int f : first) {
            sum += violation(scratch.frames()[f], options).severity;
        }
        return sum;
    };
    auto acceptable = [&](const Project& candidate, const std::vector<int>& first) {
        MotionEvaluator& evaluator = scratch;
        if (severityOfFirst(candidate, first) > 0.0) {
            return false;  // the verdict of the full evaluation: severities are never negative
        }
        evaluator.evaluate(candidate, evaluation, cancel);
        for (const FrameResult& r : evaluator.frames()) {
            if (violation(r, options).severity > 0.0) {
                return false;
            }
        }
        return true;
    };

    // At the key-frame limit an added key that no longer helps (later keys took over its work)
    // is removed to make room for one where it is needed; the best motion seen at the limit is
    // kept, and the number of such exchanges is bounded.
    Project best = motion;
    double bestScore = std::numeric_limits<double>::infinity();
    std::vector<MotionGenerationStep> bestSteps;
    std::vector<int> bestRemoved;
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
            // The frames around the removed key first: their severities alone (a lower bound
            // of the score) often exceed the best so far, and the rest need not be evaluated.
            if (severityOfFirst(without, framesAroundRemovedKey(motion, without, k)) >
                chosenScore) {
                continue;
            }
            scratch.evaluate(without, evaluation, cancel);
            const double value = score(scratch);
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

    // The frames interpolated between a key candidate at `frame` and its neighbouring keys must
    // keep valid rulings (keys optimised onto their own constraints otherwise leave invalid
    // frames between them), checked at the sampling the frames are judged at: every frame, or
    // evenly spaced ones on a long interval, and the flat key's limit rulings, which the
    // candidate sets (§2.3). With `posesFrom` (the motion's evaluation, for the frames' starting
    // poses) the nearest frames are also posed and checked for collisions, as in the evaluation.
    // Called from the shape searches' threads: its buffers are its own.
    const SegmentBuilder& judge = verify ? *verify : search;
    // `framesBetween` false: only the flat key's limit rulings. The frames are checked on
    // `threads` threads, each frame's penalty on its own, and summed in frame order: the same
    // penalty for any count.
    auto intervalPenalty = [&](const FoldParameters& candidate, int frame,
                               const std::vector<KeyFrame>& neighbours,
                               const MotionEvaluator* posesFrom, int threads,
                               bool framesBetween = true) {
        const int maxSamples = framesBetween ? 12 : 0;  // frames checked for rulings per side
        constexpr int kMaxCollisionSamples = 6;         // of which checked for collisions
        struct Check {
            FoldParameters fold;
            BuildOptions build;
            int collisionFrame = -1;  // posed and checked for collisions too (≥ 0)
            double penalty = 0.0;
        };
        std::vector<Check> checks;
        for (const KeyFrame& neighbour : neighbours) {
            if (neighbour.fold.foldAngle.size() != candidate.foldAngle.size() ||
                neighbour.fold.torsion.size() != candidate.torsion.size()) {
                continue;
            }
            const int span = std::abs(neighbour.frame - frame);
            const int samples = std::min(span - 1, maxSamples);
            const int direction = neighbour.frame > frame ? 1 : -1;
            for (int k = 1; k <= samples; ++k) {
                const double t = static_cast<double>(k) / (samples + 1);
                Check check;
                check.fold = candidate;
                for (std::size_t j = 0; j < check.fold.foldAngle.size(); ++j) {
                    check.fold.foldAngle[j] =
                        (1.0 - t) * candidate.foldAngle[j] + t * neighbour.fold.foldAngle[j];
                }
                for (std::size_t j = 0; j < check.fold.torsion.size(); ++j) {
                    check.fold.torsion[j] =
                        (1.0 - t) * candidate.torsion[j] + t * neighbour.fold.torsion[j];
                }
                if (posesFrom && options.shape.avoidCollisions && k <= kMaxCollisionSamples) {
                    check.collisionFrame =
                        frame + direction * static_cast<int>(std::lround(t * span));
                }
                checks.push_back(std::move(check));
            }
            if (neighbour.fold.isFlat()) {
                Check limit;
                limit.fold = neighbour.fold;
                limit.build.flatLimitDirection = candidate;
                checks.push_back(std::move(limit));
            }
        }
        // Per worker: the frame's shape and a pose optimiser (posed as the evaluation poses
        // interpolated frames: by the paper's metric).
        PoseOptimizerOptions framePose = shapeOptions.pose;
        framePose.definition = GapDefinition::PointToPolyline;
        const int workers = std::max(1, std::min(threads, static_cast<int>(checks.size())));
        std::vector<SegmentShape> between(static_cast<std::size_t>(workers));
        std::vector<PoseOptimizer> poses(static_cast<std::size_t>(workers),
                                         PoseOptimizer(framePose));
        parallelFor(static_cast<int>(checks.size()), workers, nullptr, [&](int index, int worker) {
            Check& check = checks[static_cast<std::size_t>(index)];
            SegmentShape& shape = between[static_cast<std::size_t>(worker)];
            BuildOptions build = check.build;
            build.rulingsOnly = check.collisionFrame < 0;  // no mesh without a collision test
            try {
                judge.build(check.fold, build, shape);
            } catch (const Error&) {
                check.penalty = 5.0;
                return;
            }
            const SegmentMetrics metrics = measureRulings(shape);
            if (!metrics.valid()) {
                check.penalty = 5.0 + 0.1 * metrics.rulingCrossingCount();
                return;
            }
            if (check.collisionFrame < 0) {
                return;
            }
            const PoseOptimization pose = poses[static_cast<std::size_t>(worker)].optimize(
                shape, judge.pattern(), posesFrom->frames()[check.collisionFrame].pose);
            const CollisionReport collisions = findCollisions(
                shape, pose.pose, judge.pattern().segmentCount(), shapeOptions.collisions);
            if (!collisions.empty()) {
                check.penalty = 1.0 + 10.0 * collisions.maxDepth;
            }
        });
        double penalty = 0.0;
        for (const Check& check : checks) {
            penalty += check.penalty;
        }
        return penalty;
    };

    shapeOptions.threads = options.threads;
    bool finalStateOpen = false;  // beyond what key frames in between can repair
    result.controlValues = static_cast<int>(motion.keyFrames.back().fold.foldAngle.size());
    if (options.optimiseFinal && !motion.keyFrames.back().fold.isFlat()) {
        KeyFrame& last = motion.keyFrames.back();
        const KeyFrame& before = motion.keyFrames[motion.keyFrames.size() - 2];
        const double designMean = meanOf(last.fold.foldAngle);
        ShapeOptimizerOptions finalOptions = shapeOptions;
        finalOptions.globalSamples = options.finalGlobalSamples;
        finalOptions.localStarts = options.finalLocalStarts;
        finalOptions.meanFoldTolerance = options.finalMeanFoldTolerance;
        // How far the final state is from closing its seam, in units of the tolerances; a
        // broken constraint outweighs any gap.
        auto openness = [&](const ShapeOptimization& shape) {
            return std::max(shape.gapAfter / options.meanGapTolerance,
                            shape.maxGapAfter / options.maxGapTolerance) +
                   (shape.constraintsMet(finalOptions) ? 0.0 : 10.0);
        };
        auto seamOpen = [&](const ShapeOptimization& shape) {
            return !shape.constraintsMet(finalOptions) ||
                   shape.gapAfter > 0.5 * options.meanGapTolerance ||
                   shape.maxGapAfter > 0.8 * options.maxGapTolerance;
        };
        struct FinalState {
            ShapeOptimization shape;
            std::vector<MotionGenerationStep> steps;
            bool improved = false;
        };
        // One search of the final state. PathCheck::Frames: the frames interpolated from the
        // key before it must keep valid rulings, and so must the flat key's limit rulings, which
        // the final shape sets (§2.3); FlatLimit: those limit rulings alone; None: neither.
        // While the seam stays open the control values are raised by two at a time from the
        // best shape so far (resampled; the mean fold kept within the tolerance of the
        // design's), kept only when the seam closes more.
        enum class PathCheck { None, FlatLimit, Frames };
        auto pathPenalty = [&](std::size_t controls, bool framesBetween) {
            KeyFrame from = before;
            from.fold = resampleFold(from.fold, controls);
            return [&, framesBetween, frame = last.frame, neighbours = std::vector<KeyFrame>{from}](
                       const FoldParameters& candidate, int threads) {
                return intervalPenalty(candidate, frame, neighbours, nullptr, threads,
                                       framesBetween);
            };
        };
        // From `from` (its pose `pose`), the mean fold kept within the tolerance of `target`.
        auto searchFinal = [&](PathCheck check, const FoldParameters& from, const SegmentPose& pose,
                               double target) {
            const bool keepPath = check == PathCheck::Frames;
            FinalState state;
            ShapeOptimizerOptions run = finalOptions;
            auto constrain = [&](ShapeOptimizerOptions& o, std::size_t controls) {
                o.candidatePenalty = check == PathCheck::None
                                         ? std::function<double(const FoldParameters&, int)>{}
                                         : pathPenalty(controls, keepPath);
            };
            constrain(run, from.foldAngle.size());
            say(check == PathCheck::Frames ? "optimising the final key frame, its path valid"
                : check == PathCheck::FlatLimit
                    ? "optimising the final key frame, the flat key's limit rulings valid"
                    : "optimising the final key frame");
            state.shape = optimiseShape(search, from, pose, run, cancel, verify);
            state.improved = state.shape.stopReason != ShapeStopReason::NoImprovement &&
                             state.shape.stopReason != ShapeStopReason::Cancelled;
            if (!state.improved) {
                return state;  // optimiseShape returned the start
            }
            state.steps.push_back(
                {last.frame, state.shape.gapBefore, state.shape.gapAfter, "final"});
            std::size_t controls = from.foldAngle.size();
            while (seamOpen(state.shape) && !cancelled() &&
                   controls + 2 <=
                       static_cast<std::size_t>(std::max(0, options.maxControlValues))) {
                controls += 2;
                const FoldParameters finer = resampleFold(state.shape.fold, controls);
                ShapeOptimizerOptions finerOptions = run;
                finerOptions.globalSamples = 0;
                finerOptions.localStarts = 1;
                constrain(finerOptions, controls);
                finerOptions.meanFoldTolerance =
                    std::max(0.0, options.finalMeanFoldTolerance -
                                      std::abs(meanOf(finer.foldAngle) - target));
                say("final key frame: " + std::to_string(controls) + " control values");
                const ShapeOptimization refined =
                    optimiseShape(search, finer, state.shape.pose, finerOptions, cancel, verify);
                if (refined.stopReason == ShapeStopReason::Cancelled ||
                    !(openness(refined) < openness(state.shape) - 1e-9)) {
                    break;
                }
                state.steps.push_back({last.frame, state.shape.gapAfter, refined.gapAfter,
                                       "final, " + std::to_string(controls) + " control values"});
                state.shape = refined;
            }
            return state;
        };
        // The final state unconstrained by its path first: when it closes within the
        // tolerances, the keys in between can repair the path. When it does not, the motion
        // fails at its last frame either way, and a final state whose path from the key before
        // keeps valid rulings fails cleanly instead of leaving invalid frames that use up the
        // key frames (measured on the design corpus: docs/dev/TESTING.md).
        // A closing final state whose flat-limit rulings (frame 0, which no key search can
        // change but through the next key's direction) are invalid is searched again with them
        // valid, and that one is taken when it closes too: repairing the flat limit from frame
        // 1 on works for some designs and not for others (corpus design 16 with its boundary
        // length moved by 1e-9 mm: it failed), so it is not left to chance when avoidable.
        auto closes = [&](const FinalState& state) {
            return state.shape.constraintsMet(finalOptions) &&
                   state.shape.gapAfter <= options.meanGapTolerance &&
                   state.shape.maxGapAfter <= options.maxGapTolerance;
        };
        const PathCheck firstCheck =
            options.finalKeepsPathValid ? PathCheck::Frames : PathCheck::None;
        // A closing final state whose flat-limit rulings are invalid: searched again with them
        // valid from where it was found, and that one taken when it closes too.
        auto withValidFlatLimit = [&](FinalState state, const FoldParameters& from,
                                      const SegmentPose& pose, double target) {
            if (options.finalKeepsPathValid || cancelled() ||
                pathPenalty(state.shape.fold.foldAngle.size(), false)(state.shape.fold, 1) <= 0.0) {
                return state;
            }
            FinalState flatValid = searchFinal(PathCheck::FlatLimit, from, pose, target);
            ++searchesDone;
            return closes(flatValid) ? std::move(flatValid) : std::move(state);
        };
        FinalState chosen = searchFinal(firstCheck, last.fold, last.pose, designMean);
        ++searchesDone;
        if (closes(chosen)) {
            chosen = withValidFlatLimit(std::move(chosen), last.fold, last.pose, designMean);
        } else if (!cancelled()) {
            // Where does the design close? A final key's fold is the designer's guess; the seam
            // closes only where its boundary creases meet by 2π/N (seam_closure.h), and that
            // may be far from the guess (corpus design 3: asked 132°, closes at 64°).
            SeamClosureOptions closure = options.seamClosure;
            closure.meanGapTolerance = options.meanGapTolerance;
            closure.maxGapTolerance = options.maxGapTolerance;
            closure.threads = options.threads;
            if (options.progress) {
                // The levels, as one key search's part of the progress.
                closure.progress = [&](int done, int levels) {
                    options.progress(
                        std::min(searchesDone * kPart + kPart * done / levels, total - 1), total);
                };
            }
            say("looking for the fold at which the design's seam closes");
            const SeamClosureSearch where =
                findSeamClosures(search, last.fold, finalOptions, closure, cancel, verify);
            ++searchesDone;
            result.seamClosure = where.summary(designMean);
            bool moved = false;
            int tries = 0;
            for (int index : where.closing) {
                if (!options.finalFoldMayMove || cancelled() || tries == kMaxClosingLevelsTried) {
                    break;
                }
                ++tries;
                const SeamClosureLevel& level = where.levels[static_cast<std::size_t>(index)];
                say("folding the final key frame to a mean fold of " +
                    formatDegrees(level.meanFold) + ", where its seam closes");
                FinalState there = searchFinal(firstCheck, level.fold, level.pose, level.meanFold);
                ++searchesDone;
                there.improved = true;  // unimproved, it is the level's shape: still a change
                if (closes(there)) {
                    chosen = withValidFlatLimit(std::move(there), level.fold, level.pose,
                                                level.meanFold);
                    chosen.improved = true;
                    result.finalFoldMoved = true;
                    moved = true;
                    break;
                }
            }
            if (tries > 0 && !moved) {
                result.seamClosure +=
                    "; searched from there, the final state did not close within "
                    "the tolerances";
            }
            if (!moved && !options.finalKeepsPathValid && !cancelled()) {
                // Fails at its last frame either way: a final state whose path from the key
                // before keeps valid rulings fails cleanly instead of leaving invalid frames that
                // use up the key frames (measured on the design corpus: docs/dev/TESTING.md).
                chosen = searchFinal(PathCheck::Frames, last.fold, last.pose, designMean);
                ++searchesDone;
            }
        }
        if (chosen.improved) {
            const std::size_t controls = chosen.shape.fold.foldAngle.size();
            for (KeyFrame& key : motion.keyFrames) {
                key.fold = resampleFold(key.fold, controls);
            }
            last.fold = chosen.shape.fold;
            last.pose = chosen.shape.pose;
            result.steps.insert(result.steps.end(), chosen.steps.begin(), chosen.steps.end());
        }
        // Clearly open: the last frame misses whatever the frames before it do (a final state
        // just outside the tolerances is left to the evaluation at the export sampling).
        constexpr double kClearlyOpen = 1.5;  // tolerances
        finalStateOpen = !closes(chosen) && openness(chosen.shape) > kClearlyOpen;
        result.finalSearch = chosen.shape.summary();
        result.askedFinalMeanFold = designMean;
        result.finalMeanFold = meanOf(last.fold.foldAngle);
        result.controlValues = static_cast<int>(last.fold.foldAngle.size());
    }

    // At the key-frame limit, a frame that collides between two keys may be repaired by
    // re-optimising one of them (not the flat one) with the collisions of the frames it
    // interpolates counted too. Returns true when the motion's score improved.
    int refinements = 0;
    auto refineKeyNear = [&](int frame, const MotionEvaluator& evaluator, double current) {
        const int after = motion.keyFrameInsertionIndex(frame);
        std::vector<int> keys;  // the nearer key first
        const int previous = after - 1, next = after;
        const bool previousFirst =
            frame - motion.keyFrames[previous].frame <= motion.keyFrames[next].frame - frame;
        for (int k :
             previousFirst ? std::vector<int>{previous, next} : std::vector<int>{next, previous}) {
            const bool last = k + 1 == static_cast<int>(motion.keyFrames.size());
            if (k > 0 && (!last || options.optimiseFinal) && !motion.keyFrames[k].fold.isFlat()) {
                keys.push_back(k);
            }
        }
        for (int k : keys) {
            if (cancelled()) {
                return false;
            }
            KeyFrame& key = motion.keyFrames[k];
            say("refining key frame " + key.name + " for frame " + std::to_string(frame) +
                " (collisions)");
            std::vector<KeyFrame> neighbours{motion.keyFrames[k - 1]};
            if (k + 1 < static_cast<int>(motion.keyFrames.size())) {
                neighbours.push_back(motion.keyFrames[k + 1]);
            }
            ShapeOptimizerOptions refineOptions = shapeOptions;
            refineOptions.maxEvaluations = std::max(1, shapeOptions.maxEvaluations / 2);
            refineOptions.candidatePenalty = [&, at = key.frame](const FoldParameters& candidate,
                                                                 int threads) {
                return intervalPenalty(candidate, at, neighbours, &evaluator, threads);
            };
            const ShapeOptimization refined =
                optimiseShape(search, key.fold, key.pose, refineOptions, cancel, verify);
            ++searchesDone;
            if (refined.stopReason == ShapeStopReason::Cancelled ||
                refined.stopReason == ShapeStopReason::NoImprovement) {
                continue;
            }
            Project candidate = motion;
            candidate.keyFrames[k].fold = refined.fold;
            candidate.keyFrames[k].pose = refined.pose;
            scratch.evaluate(candidate, evaluation, cancel);
            if (score(scratch) < current) {
                result.steps.push_back(
                    {key.frame, refined.gapBefore, refined.gapAfter,
                     "refined for collisions at frame " + std::to_string(frame)});
                motion = std::move(candidate);
                return true;
            }
        }
        return false;
    };

    result.stop = MotionGenerationStop::WithinTolerance;
    for (;;) {
        if (cancelled()) {
            result.stop = MotionGenerationStop::Cancelled;
            break;
        }
        if (finalStateOpen) {
            result.stop = MotionGenerationStop::FinalStateOpen;
            break;
        }
        MotionEvaluator& evaluator = main;
        evaluator.evaluate(motion, evaluation, cancel);
        const double current = score(evaluator);
        const bool atLimit = static_cast<int>(motion.keyFrames.size()) >= options.maxKeyFrames;
        if (atLimit && current < bestScore) {  // the exchanges' candidates
            best = motion;
            bestScore = current;
            bestSteps = result.steps;
            bestRemoved = result.removedKeyFrames;
        }
        Violation worst;
        const int frame = worstFrame(evaluator, worst);
        if (frame < 0) {
            break;
        }
        if (atLimit) {
            // An exchange must pay off: the next one only after the best motion improved.
            if (exchanges < options.maxKeyFrames && bestScore < scoreAtLastExchange &&
                freeOneKey(current)) {
                ++exchanges;
                scoreAtLastExchange = bestScore;
                continue;
            }
            if (worst.why == "collisions" && refinements < options.maxKeyFrames &&
                refineKeyNear(frame, evaluator, current)) {
                ++refinements;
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
        const int after = motion.keyFrameInsertionIndex(frame);
        ShapeOptimizerOptions keyOptions = shapeOptions;
        keyOptions.globalSamples = options.keyGlobalSamples;
        keyOptions.localStarts = options.keyLocalStarts;
        keyOptions.candidatePenalty =
            [&, frame,
             neighbours =
                 std::vector<KeyFrame>{motion.keyFrames[after - 1], motion.keyFrames[after]}](
                const FoldParameters& candidate, int threads) {
                return intervalPenalty(candidate, frame, neighbours, nullptr, threads);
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
        result.steps.push_back(
            {frame, judgedGap(start.evaluation, options).mean, shape.gapAfter, worst.why});
        if (shape.stopReason == ShapeStopReason::NoImprovement && worst.why != "gap" &&
            worst.why != "max gap") {
            // Even as a key frame of its own the frame stays broken: more keys will not help.
            result.stop = MotionGenerationStop::NoProgress;
            break;
        }
    }

    if (result.stop == MotionGenerationStop::KeyFrameLimit && std::isfinite(bestScore)) {
        motion = best;  // the exchanges may have ended on a worse motion than one they passed
        result.steps = bestSteps;
        result.removedKeyFrames = bestRemoved;
    }

    // Fewer key frames: drop each added one whose absence keeps every frame acceptable.
    if (result.stop == MotionGenerationStop::WithinTolerance) {
        for (std::size_t k = 1; k + 1 < motion.keyFrames.size() && !cancelled();) {
            Project without = motion;
            without.keyFrames.erase(without.keyFrames.begin() + static_cast<std::ptrdiff_t>(k));
            say("trying without key frame " + motion.keyFrames[k].name);
            if (acceptable(without, framesAroundRemovedKey(motion, without, k))) {
                result.removedKeyFrames.push_back(motion.keyFrames[k].frame);
                motion = std::move(without);
            } else {
                ++k;
            }
        }
    }

    // The result, measured: key frames included (an optimised key may still miss the
    // tolerance, and then the motion does too).
    MotionEvaluator& evaluator = main;
    evaluator.evaluate(motion, evaluation);
    bool withinTolerance = true;
    std::vector<std::pair<Violation, int>> misses;
    for (int f = 0; f < motion.motion.frameCount; ++f) {
        const FrameResult& r = evaluator.frames()[f];
        const Violation v = violation(r, options);
        withinTolerance = withinTolerance && v.severity == 0.0;
        if (v.severity > 0.0) {
            misses.emplace_back(v, f);
        }
        const GapMetrics& gap = judgedGap(r.evaluation, options);
        if (gap.mean > result.worstMeanGap) {
            result.worstMeanGap = gap.mean;
            result.worstMeanGapFrame = f;
        }
        result.worstMaxGap = std::max(result.worstMaxGap, gap.max);
        result.invalidFrames += r.valid() ? 0 : 1;
        result.collidingFrames += r.evaluation.collisions.empty() ? 0 : 1;
    }
    std::stable_sort(misses.begin(), misses.end(),
                     [](const auto& a, const auto& b) { return a.first.worseThan(b.first); });
    for (const auto& [v, f] : misses) {
        const FrameEvaluation& e = evaluator.frames()[f].evaluation;
        result.misses.push_back({f, v.why, judgedGap(e, options).mean, judgedGap(e, options).max,
                                 e.collisions.empty() ? 0.0 : e.collisions.maxDepth,
                                 e.metrics.rulingCrossingCount()});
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
