#include "rotafold/motion_generator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "motion_generator_stages.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/metrics.h"
#include "rotafold/parallel.h"
#include "rotafold/pose_optimizer.h"

namespace rotafold {

namespace generation {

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

namespace {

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

MotionGenerator::MotionGenerator(const Project& project, const MotionGenerationOptions& requested,
                                 const std::atomic<bool>* cancel,
                                 const std::function<void(const std::string&)>& report)
    : m_cancel(cancel),
      m_report(report),
      m_options([&] {
          requested.validate();
          project.validate();
          MotionGenerationOptions options = requested;
          options.contactTolerance =
              requested.contactTolerance.value_or(project.motion.paperThickness);
          if (project.keyFrames.size() < 2) {
              throw InvalidInputError(
                  "the motion needs its flat and its final key frame to start from");
          }
          return options;
      }()),
      m_began(Clock::now()),
      m_result([&] {
          MotionGeneration result;
          result.gap = m_options.gap;
          result.project = project;
          if (m_options.fromFlatAndFinal) {
              result.project.keyFrames = {project.keyFrames.front(), project.keyFrames.back()};
          }
          result.project.motion.optimisePoseEveryFrame = true;
          return result;
      }()),
      m_search(makeBuilder(m_result.project, searchSampling(m_result.project.editSampling))),
      m_verification(makeBuilder(m_result.project, m_result.project.exportSampling)),
      m_verify(m_options.verifyAtExportSampling ? &m_verification : nullptr),
      m_total(kPart * std::max(1, m_options.maxKeyFrames - 1)),
      m_best(m_result.project) {
    m_shapeOptions = m_options.shape;
    if (m_options.progress) {
        m_shapeOptions.progress = [this](int evaluations, int maxEvaluations) {
            const int done =
                m_searchesDone * kPart + kPart * evaluations / std::max(1, maxEvaluations);
            m_options.progress(std::min(done, m_total - 1), m_total);
        };
    }
    m_shapeOptions.collisions.contactTolerance = *m_options.contactTolerance;
    m_shapeOptions.pose.definition = m_options.gap;
    m_shapeOptions.pose.gapSamples = motion().editSampling.gapSamples;  // as frames are measured
    m_shapeOptions.threads = m_options.threads;
    // Every frame is judged at the sampling the motion is exported at when the keys are verified
    // there: coarse meshes miss collisions between faces that the fine one has.
    m_evaluation.sampling =
        m_options.verifyAtExportSampling ? motion().exportSampling : motion().editSampling;
    m_evaluation.contactTolerance = m_options.contactTolerance;
    m_evaluation.threads = m_options.threads;
}

MotionGeneration MotionGenerator::run() {
    m_result.controlValues = static_cast<int>(motion().keyFrames.back().fold.foldAngle.size());
    if (m_options.optimiseFinal && !motion().keyFrames.back().fold.isFlat()) {
        optimiseFinalState();
    }
    addKeyFramesWhereNeeded();
    keepTheBestAtTheLimit();
    removeUnneededKeyFrames();
    measureTheResult();
    return std::move(m_result);
}

// ---- Judging frames and motions ---------------------------------------------------------------

void MotionGenerator::say(const std::string& stage) const {
    if (m_report) {
        m_report(stage);
    }
}

int MotionGenerator::worstFrame(const MotionEvaluator& evaluator, Violation& worst) const {
    int frame = -1;
    worst = {};
    for (int f = 0; f < m_result.project.motion.frameCount; ++f) {
        const FrameResult& r = evaluator.frames()[f];
        if (r.state.keyIndex >= 0) {
            continue;  // a key frame is what it is; its neighbours are what can change
        }
        const Violation v = violation(r, m_options);
        if (v.severity > 0.0 && v.worseThan(worst)) {
            worst = v;
            frame = f;
        }
    }
    return frame;
}

double MotionGenerator::score(const MotionEvaluator& evaluator) const {
    double sum = 0.0;
    for (const FrameResult& r : evaluator.frames()) {
        sum += violation(r, m_options).severity;
    }
    return sum;
}

double MotionGenerator::severityOfFirst(const Project& candidate, const std::vector<int>& first) {
    if (first.empty()) {
        return 0.0;
    }
    MotionEvaluationOptions firstOnly = m_evaluation;
    firstOnly.onlyFrames = first;
    m_scratch.evaluate(candidate, firstOnly, m_cancel);
    double sum = 0.0;
    for (const int f : first) {
        sum += violation(m_scratch.frames()[f], m_options).severity;
    }
    return sum;
}

bool MotionGenerator::acceptable(const Project& candidate, const std::vector<int>& first) {
    if (severityOfFirst(candidate, first) > 0.0) {
        return false;  // the verdict of the full evaluation: severities are never negative
    }
    m_scratch.evaluate(candidate, m_evaluation, m_cancel);
    for (const FrameResult& r : m_scratch.frames()) {
        if (violation(r, m_options).severity > 0.0) {
            return false;
        }
    }
    return true;
}

// The frames interpolated between a key candidate at `frame` and its neighbouring keys must keep
// valid rulings (keys optimised onto their own constraints otherwise leave invalid frames between
// them), checked at the sampling the frames are judged at: every frame, or evenly spaced ones on
// a long interval, and the flat key's limit rulings, which the candidate sets (MATH.md §2.3).
// With `posesFrom` (the motion's evaluation, for the frames' starting poses) the nearest frames
// are also posed and checked for collisions, as in the evaluation. Called from the shape
// searches' threads: its buffers are its own. `framesBetween` false: only the flat key's limit
// rulings. The frames are checked on `threads` threads, each frame's penalty on its own, and
// summed in frame order: the same penalty for any count.
double MotionGenerator::intervalPenalty(const FoldParameters& candidate, int frame,
                                        const std::vector<KeyFrame>& neighbours,
                                        const MotionEvaluator* posesFrom, int threads,
                                        bool framesBetween) const {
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
            if (posesFrom && m_options.shape.avoidCollisions && k <= kMaxCollisionSamples) {
                check.collisionFrame = frame + direction * static_cast<int>(std::lround(t * span));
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
    PoseOptimizerOptions framePose = m_shapeOptions.pose;
    framePose.definition = GapDefinition::PointToPolyline;
    const int workers = std::max(1, std::min(threads, static_cast<int>(checks.size())));
    std::vector<SegmentShape> between(static_cast<std::size_t>(workers));
    std::vector<PoseOptimizer> poses(static_cast<std::size_t>(workers), PoseOptimizer(framePose));
    const SegmentBuilder& judge = m_verify ? *m_verify : m_search;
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
            shape, pose.pose, judge.pattern().segmentCount(), m_shapeOptions.collisions);
        if (!collisions.empty()) {
            check.penalty = 1.0 + 10.0 * collisions.maxDepth;
        }
    });
    double penalty = 0.0;
    for (const Check& check : checks) {
        penalty += check.penalty;
    }
    return penalty;
}

// ---- Adding key frames ------------------------------------------------------------------------

void MotionGenerator::addKeyFramesWhereNeeded() {
    m_result.stop = MotionGenerationStop::WithinTolerance;
    for (;;) {
        if (cancelled()) {
            m_result.stop = MotionGenerationStop::Cancelled;
            return;
        }
        if (m_finalStateOpen) {
            m_result.stop = MotionGenerationStop::FinalStateOpen;
            return;
        }
        MotionEvaluator& evaluator = m_main;
        evaluator.evaluate(motion(), m_evaluation, m_cancel);
        const double current = score(evaluator);
        const bool atLimit = static_cast<int>(motion().keyFrames.size()) >= m_options.maxKeyFrames;
        if (atLimit && current < m_bestScore) {  // the exchanges' candidates
            m_best = motion();
            m_bestScore = current;
            m_bestSteps = m_result.steps;
            m_bestRemoved = m_result.removedKeyFrames;
        }
        Violation worst;
        const int frame = worstFrame(evaluator, worst);
        if (frame < 0) {
            return;
        }
        if (atLimit) {
            // An exchange must pay off: the next one only after the best motion improved.
            if (m_exchanges < m_options.maxKeyFrames && m_bestScore < m_scoreAtLastExchange &&
                freeOneKey(current)) {
                ++m_exchanges;
                m_scoreAtLastExchange = m_bestScore;
                continue;
            }
            if (worst.why == "collisions" && m_refinements < m_options.maxKeyFrames &&
                refineKeyNear(frame, evaluator, current)) {
                ++m_refinements;
                continue;
            }
            m_result.stop = MotionGenerationStop::KeyFrameLimit;
            return;
        }
        if (!addKeyFrameAt(frame, worst, evaluator)) {
            return;
        }
    }
}

bool MotionGenerator::addKeyFrameAt(int frame, const Violation& worst,
                                    const MotionEvaluator& evaluator) {
    // Continuation: the new key starts from what its neighbouring solutions interpolate.
    const FrameResult& start = evaluator.frames()[frame];
    std::ostringstream stage;
    stage << "key frame " << motion().keyFrames.size() + 1 << ": frame " << frame << " ("
          << worst.why << ")";
    say(stage.str());
    const int after = motion().keyFrameInsertionIndex(frame);
    ShapeOptimizerOptions keyOptions = m_shapeOptions;
    keyOptions.globalSamples = m_options.keyGlobalSamples;
    keyOptions.localStarts = m_options.keyLocalStarts;
    keyOptions.candidatePenalty = [this, frame,
                                   neighbours = std::vector<KeyFrame>{motion().keyFrames[after - 1],
                                                                      motion().keyFrames[after]}](
                                      const FoldParameters& candidate, int threads) {
        return intervalPenalty(candidate, frame, neighbours, nullptr, threads);
    };
    const ShapeOptimization shape =
        optimiseShape(m_search, start.state.fold, start.pose, keyOptions, m_cancel, m_verify);
    ++m_searchesDone;
    if (shape.stopReason == ShapeStopReason::Cancelled) {
        m_result.stop = MotionGenerationStop::Cancelled;
        return false;
    }
    KeyFrame key;
    key.name = "frame " + std::to_string(frame);
    key.frame = frame;
    key.fold = shape.fold;
    key.pose = shape.pose;
    motion().keyFrames.insert(motion().keyFrames.begin() + motion().keyFrameInsertionIndex(frame),
                              key);
    m_lastAddedFrame = frame;
    m_result.steps.push_back(
        {frame, judgedGap(start.evaluation, m_options).mean, shape.gapAfter, worst.why});
    if (shape.stopReason == ShapeStopReason::NoImprovement && worst.why != "gap" &&
        worst.why != "max gap") {
        // Even as a key frame of its own the frame stays broken: more keys will not help.
        m_result.stop = MotionGenerationStop::NoProgress;
        return false;
    }
    return true;
}

bool MotionGenerator::freeOneKey(double current) {
    Project& keys = motion();
    std::size_t chosen = 0;
    double chosenScore = current;
    for (std::size_t k = 1; k + 1 < keys.keyFrames.size() && !cancelled(); ++k) {
        if (keys.keyFrames[k].frame == m_lastAddedFrame) {
            continue;  // it was just added where it was needed most
        }
        Project without = keys;
        without.keyFrames.erase(without.keyFrames.begin() + static_cast<std::ptrdiff_t>(k));
        // The frames around the removed key first: their severities alone (a lower bound of
        // the score) often exceed the best so far, and the rest need not be evaluated.
        if (severityOfFirst(without, framesAroundRemovedKey(keys, without, k)) > chosenScore) {
            continue;
        }
        m_scratch.evaluate(without, m_evaluation, m_cancel);
        const double value = score(m_scratch);
        if (value <= chosenScore) {
            chosen = k;
            chosenScore = value;
        }
    }
    if (chosen == 0 || cancelled()) {
        return false;
    }
    say("key frame " + keys.keyFrames[chosen].name + " is no longer needed: removed");
    m_result.removedKeyFrames.push_back(keys.keyFrames[chosen].frame);
    keys.keyFrames.erase(keys.keyFrames.begin() + static_cast<std::ptrdiff_t>(chosen));
    return true;
}

bool MotionGenerator::refineKeyNear(int frame, const MotionEvaluator& evaluator, double current) {
    const int after = motion().keyFrameInsertionIndex(frame);
    std::vector<int> keys;  // the nearer key first (not the flat one)
    const int previous = after - 1, next = after;
    const bool previousFirst =
        frame - motion().keyFrames[previous].frame <= motion().keyFrames[next].frame - frame;
    for (int k :
         previousFirst ? std::vector<int>{previous, next} : std::vector<int>{next, previous}) {
        const bool last = k + 1 == static_cast<int>(motion().keyFrames.size());
        if (k > 0 && (!last || m_options.optimiseFinal) && !motion().keyFrames[k].fold.isFlat()) {
            keys.push_back(k);
        }
    }
    for (int k : keys) {
        if (cancelled()) {
            return false;
        }
        KeyFrame& key = motion().keyFrames[k];
        say("refining key frame " + key.name + " for frame " + std::to_string(frame) +
            " (collisions)");
        std::vector<KeyFrame> neighbours{motion().keyFrames[k - 1]};
        if (k + 1 < static_cast<int>(motion().keyFrames.size())) {
            neighbours.push_back(motion().keyFrames[k + 1]);
        }
        ShapeOptimizerOptions refineOptions = m_shapeOptions;
        refineOptions.maxEvaluations = std::max(1, m_shapeOptions.maxEvaluations / 2);
        refineOptions.candidatePenalty = [&, at = key.frame](const FoldParameters& candidate,
                                                             int threads) {
            return intervalPenalty(candidate, at, neighbours, &evaluator, threads);
        };
        const ShapeOptimization refined =
            optimiseShape(m_search, key.fold, key.pose, refineOptions, m_cancel, m_verify);
        ++m_searchesDone;
        if (refined.stopReason == ShapeStopReason::Cancelled ||
            refined.stopReason == ShapeStopReason::NoImprovement) {
            continue;
        }
        Project candidate = motion();
        candidate.keyFrames[k].fold = refined.fold;
        candidate.keyFrames[k].pose = refined.pose;
        m_scratch.evaluate(candidate, m_evaluation, m_cancel);
        if (score(m_scratch) < current) {
            m_result.steps.push_back({key.frame, refined.gapBefore, refined.gapAfter,
                                      "refined for collisions at frame " + std::to_string(frame)});
            motion() = std::move(candidate);
            return true;
        }
    }
    return false;
}

void MotionGenerator::keepTheBestAtTheLimit() {
    if (m_result.stop == MotionGenerationStop::KeyFrameLimit && std::isfinite(m_bestScore)) {
        motion() = m_best;  // the exchanges may have ended on a worse motion than one they passed
        m_result.steps = m_bestSteps;
        m_result.removedKeyFrames = m_bestRemoved;
    }
}

// Fewer key frames: drop each added one whose absence keeps every frame acceptable.
void MotionGenerator::removeUnneededKeyFrames() {
    if (m_result.stop != MotionGenerationStop::WithinTolerance) {
        return;
    }
    for (std::size_t k = 1; k + 1 < motion().keyFrames.size() && !cancelled();) {
        Project without = motion();
        without.keyFrames.erase(without.keyFrames.begin() + static_cast<std::ptrdiff_t>(k));
        say("trying without key frame " + motion().keyFrames[k].name);
        if (acceptable(without, framesAroundRemovedKey(motion(), without, k))) {
            m_result.removedKeyFrames.push_back(motion().keyFrames[k].frame);
            motion() = std::move(without);
        } else {
            ++k;
        }
    }
}

// The result, measured: key frames included (an optimised key may still miss the tolerance,
// and then the motion does too).
void MotionGenerator::measureTheResult() {
    MotionEvaluator& evaluator = m_main;
    evaluator.evaluate(motion(), m_evaluation);
    bool withinTolerance = true;
    std::vector<std::pair<Violation, int>> misses;
    for (int f = 0; f < motion().motion.frameCount; ++f) {
        const FrameResult& r = evaluator.frames()[f];
        const Violation v = violation(r, m_options);
        withinTolerance = withinTolerance && v.severity == 0.0;
        if (v.severity > 0.0) {
            misses.emplace_back(v, f);
        }
        const GapMetrics& gap = judgedGap(r.evaluation, m_options);
        if (gap.mean > m_result.worstMeanGap) {
            m_result.worstMeanGap = gap.mean;
            m_result.worstMeanGapFrame = f;
        }
        m_result.worstMaxGap = std::max(m_result.worstMaxGap, gap.max);
        m_result.invalidFrames += r.valid() ? 0 : 1;
        m_result.collidingFrames += r.evaluation.collisions.empty() ? 0 : 1;
    }
    std::stable_sort(misses.begin(), misses.end(),
                     [](const auto& a, const auto& b) { return a.first.worseThan(b.first); });
    for (const auto& [v, f] : misses) {
        const FrameEvaluation& e = evaluator.frames()[f].evaluation;
        m_result.misses.push_back(
            {f, v.why, judgedGap(e, m_options).mean, judgedGap(e, m_options).max,
             e.collisions.empty() ? 0.0 : e.collisions.maxDepth, e.metrics.rulingCrossingCount()});
    }
    if (!withinTolerance && m_result.stop == MotionGenerationStop::WithinTolerance) {
        m_result.stop = MotionGenerationStop::NoProgress;
    }
    m_result.seconds = std::chrono::duration<double>(Clock::now() - m_began).count();
    if (m_options.progress) {
        m_options.progress(m_total, m_total);
    }
}

}  // namespace generation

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
    closedStateSearch.validate();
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
    return generation::MotionGenerator(project, requested, cancel, report).run();
}

}  // namespace rotafold
