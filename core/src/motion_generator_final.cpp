// Generate Motion's first stage: the final key frame's shape and pose (MATH.md §10, motion
// generation). The final state is searched unconstrained by its path first: when it closes within
// the tolerances, the keys in between can repair the path. When it does not, the design may close
// elsewhere (findSeamClosures: where its boundary creases meet by 2π/N), and the final state is
// searched again from the nearest closing levels; when none closes, a final state whose path from
// the key before keeps valid rulings fails cleanly instead of leaving invalid frames that use up
// the key frames (measured on the design corpus: docs/dev/TESTING.md).
#include <algorithm>
#include <cmath>

#include "motion_generator_stages.h"
#include "rotafold/seam_closure.h"

namespace rotafold::generation {

namespace {

// Closing levels (nearest the design's fold first) searched from before the final state is given
// up: each costs a final-state search.
constexpr int kMaxClosingLevelsTried = 3;

// Clearly open: the last frame misses whatever the frames before it do (a final state just
// outside the tolerances is left to the evaluation at the export sampling).
constexpr double kClearlyOpen = 1.5;  // tolerances

}  // namespace

// How far the final state is from closing its seam, in units of the tolerances; a broken
// constraint outweighs any gap.
double MotionGenerator::openness(const ShapeOptimization& shape) const {
    return std::max(shape.gapAfter / m_options.meanGapTolerance,
                    shape.maxGapAfter / m_options.maxGapTolerance) +
           (shape.constraintsMet(m_finalOptions) ? 0.0 : 10.0);
}

bool MotionGenerator::seamOpen(const ShapeOptimization& shape) const {
    return !shape.constraintsMet(m_finalOptions) ||
           shape.gapAfter > 0.5 * m_options.meanGapTolerance ||
           shape.maxGapAfter > 0.8 * m_options.maxGapTolerance;
}

bool MotionGenerator::closes(const FinalState& state) const {
    return state.shape.constraintsMet(m_finalOptions) &&
           state.shape.gapAfter <= m_options.meanGapTolerance &&
           state.shape.maxGapAfter <= m_options.maxGapTolerance;
}

// The final candidate's path from the key before it (resampled to `controls` values).
std::function<double(const FoldParameters&, int)> MotionGenerator::pathPenalty(
    std::size_t controls, bool framesBetween) const {
    const std::vector<KeyFrame>& keys = m_result.project.keyFrames;
    KeyFrame from = keys[keys.size() - 2];
    from.fold = resampleFold(from.fold, controls);
    return
        [this, framesBetween, frame = keys.back().frame, neighbours = std::vector<KeyFrame>{from}](
            const FoldParameters& candidate, int threads) {
            return intervalPenalty(candidate, frame, neighbours, nullptr, threads, framesBetween);
        };
}

// One search of the final state from `from` (its pose `pose`), the mean fold kept within the
// tolerance of `target`. While the seam stays open the control values are raised by two at a
// time from the best shape so far (resampled; the mean fold kept within the tolerance of the
// design's), kept only when the seam closes more.
MotionGenerator::FinalState MotionGenerator::searchFinal(PathCheck check,
                                                         const FoldParameters& from,
                                                         const SegmentPose& pose, double target) {
    const bool keepPath = check == PathCheck::Frames;
    const int lastFrame = motion().keyFrames.back().frame;
    FinalState state;
    ShapeOptimizerOptions run = m_finalOptions;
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
    state.shape = optimiseShape(m_search, from, pose, run, m_cancel, m_verify);
    state.improved = state.shape.stopReason != ShapeStopReason::NoImprovement &&
                     state.shape.stopReason != ShapeStopReason::Cancelled;
    if (!state.improved) {
        return state;  // optimiseShape returned the start
    }
    state.steps.push_back({lastFrame, state.shape.gapBefore, state.shape.gapAfter, "final"});
    std::size_t controls = from.foldAngle.size();
    while (seamOpen(state.shape) && !cancelled() &&
           controls + 2 <= static_cast<std::size_t>(std::max(0, m_options.maxControlValues))) {
        controls += 2;
        const FoldParameters finer = resampleFold(state.shape.fold, controls);
        ShapeOptimizerOptions finerOptions = run;
        finerOptions.globalSamples = 0;
        finerOptions.localStarts = 1;
        constrain(finerOptions, controls);
        finerOptions.meanFoldTolerance = std::max(
            0.0, m_options.finalMeanFoldTolerance - std::abs(meanOf(finer.foldAngle) - target));
        say("final key frame: " + std::to_string(controls) + " control values");
        const ShapeOptimization refined =
            optimiseShape(m_search, finer, state.shape.pose, finerOptions, m_cancel, m_verify);
        if (refined.stopReason == ShapeStopReason::Cancelled ||
            !(openness(refined) < openness(state.shape) - 1e-9)) {
            break;
        }
        state.steps.push_back({lastFrame, state.shape.gapAfter, refined.gapAfter,
                               "final, " + std::to_string(controls) + " control values"});
        state.shape = refined;
    }
    return state;
}

// A closing final state whose flat-limit rulings (frame 0, which no key search can change but
// through the next key's direction) are invalid is searched again with them valid from where it
// was found, and that one is taken when it closes too: repairing the flat limit from frame 1 on
// works for some designs and not for others (corpus design 16 with its boundary length moved by
// 1e-9 mm: it failed), so it is not left to chance when avoidable.
MotionGenerator::FinalState MotionGenerator::withValidFlatLimit(FinalState state,
                                                                const FoldParameters& from,
                                                                const SegmentPose& pose,
                                                                double target) {
    if (m_options.finalKeepsPathValid || cancelled() ||
        pathPenalty(state.shape.fold.foldAngle.size(), false)(state.shape.fold, 1) <= 0.0) {
        return state;
    }
    FinalState flatValid = searchFinal(PathCheck::FlatLimit, from, pose, target);
    ++m_searchesDone;
    return closes(flatValid) ? std::move(flatValid) : std::move(state);
}

// Where does the design close? A final key's fold is the designer's guess; the seam closes only
// where its boundary creases meet by 2π/N (seam_closure.h), and that may be far from the guess
// (corpus design 3: asked 132°, closes at 64°).
bool MotionGenerator::moveToWhereTheSeamCloses(FinalState& chosen, double designMean) {
    const KeyFrame& last = motion().keyFrames.back();
    SeamClosureOptions closure = m_options.seamClosure;
    closure.meanGapTolerance = m_options.meanGapTolerance;
    closure.maxGapTolerance = m_options.maxGapTolerance;
    closure.threads = m_options.threads;
    if (m_options.progress) {
        // The levels, as one key search's part of the progress.
        closure.progress = [this](int done, int levels) {
            m_options.progress(
                std::min(m_searchesDone * kPart + kPart * done / levels, m_total - 1), m_total);
        };
    }
    say("looking for the fold at which the design's seam closes");
    const SeamClosureSearch where =
        findSeamClosures(m_search, last.fold, m_finalOptions, closure, m_cancel, m_verify);
    ++m_searchesDone;
    m_result.seamClosure = where.summary(designMean);
    const PathCheck firstCheck =
        m_options.finalKeepsPathValid ? PathCheck::Frames : PathCheck::None;
    int tries = 0;
    for (int index : where.closing) {
        if (!m_options.finalFoldMayMove || cancelled() || tries == kMaxClosingLevelsTried) {
            break;
        }
        ++tries;
        const SeamClosureLevel& level = where.levels[static_cast<std::size_t>(index)];
        say("folding the final key frame to a mean fold of " + formatDegrees(level.meanFold) +
            ", where its seam closes");
        FinalState there = searchFinal(firstCheck, level.fold, level.pose, level.meanFold);
        ++m_searchesDone;
        there.improved = true;  // unimproved, it is the level's shape: still a change
        if (closes(there)) {
            chosen = withValidFlatLimit(std::move(there), level.fold, level.pose, level.meanFold);
            chosen.improved = true;
            m_result.finalFoldMoved = true;
            return true;
        }
    }
    if (tries > 0) {
        m_result.seamClosure +=
            "; searched from there, the final state did not close within the tolerances";
    }
    return false;
}

void MotionGenerator::optimiseFinalState() {
    KeyFrame& last = motion().keyFrames.back();
    const double designMean = meanOf(last.fold.foldAngle);
    m_finalOptions = m_shapeOptions;
    m_finalOptions.globalSamples = m_options.finalGlobalSamples;
    m_finalOptions.localStarts = m_options.finalLocalStarts;
    m_finalOptions.meanFoldTolerance = m_options.finalMeanFoldTolerance;
    const PathCheck firstCheck =
        m_options.finalKeepsPathValid ? PathCheck::Frames : PathCheck::None;
    FinalState chosen = searchFinal(firstCheck, last.fold, last.pose, designMean);
    ++m_searchesDone;
    if (closes(chosen)) {
        chosen = withValidFlatLimit(std::move(chosen), last.fold, last.pose, designMean);
    } else if (!cancelled()) {
        const bool moved = moveToWhereTheSeamCloses(chosen, designMean);
        if (!moved && !m_options.finalKeepsPathValid && !cancelled()) {
            // Fails at its last frame either way: a final state whose path from the key before
            // keeps valid rulings fails cleanly.
            chosen = searchFinal(PathCheck::Frames, last.fold, last.pose, designMean);
            ++m_searchesDone;
        }
    }
    if (chosen.improved) {
        const std::size_t controls = chosen.shape.fold.foldAngle.size();
        for (KeyFrame& key : motion().keyFrames) {
            key.fold = resampleFold(key.fold, controls);
        }
        last.fold = chosen.shape.fold;
        last.pose = chosen.shape.pose;
        m_result.steps.insert(m_result.steps.end(), chosen.steps.begin(), chosen.steps.end());
    }
    m_finalStateOpen = !closes(chosen) && openness(chosen.shape) > kClearlyOpen;
    m_result.finalSearch = chosen.shape.summary();
    m_result.askedFinalMeanFold = designMean;
    m_result.finalMeanFold = meanOf(last.fold.foldAngle);
    m_result.controlValues = static_cast<int>(last.fold.foldAngle.size());
}

}  // namespace rotafold::generation
