// Generate Motion's first stage: the final key frame's shape and pose (MATH.md §10, motion
// generation). The final state is searched unconstrained by its path first: when it closes within
// the tolerances, the keys in between can repair the path. When it does not, the design may close
// elsewhere (findSeamClosures: where its boundary creases meet by 2π/N), and the final state is
// searched again from the nearest closing levels; when none closes, a final state whose path from
// the key before keeps valid rulings fails cleanly instead of leaving invalid frames that use up
// the key frames (measured on the design corpus: docs/dev/TESTING.md).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "motion_generator_stages.h"
#include "rotafold/gap.h"
#include "rotafold/metrics.h"
#include "rotafold/seam_closure.h"

namespace rotafold::generation {

namespace {

// Closing levels (nearest the design's fold first) searched from before the final state is given
// up: each costs a final-state search.
constexpr int kMaxClosingLevelsTried = 3;

// Clearly open: the last frame misses whatever the frames before it do (a final state just
// outside the tolerances is left to the evaluation at the export sampling).
constexpr double kClearlyOpen = 1.5;  // tolerances

// A state the global search found this near the tolerances (and otherwise valid) is searched
// from by the local final-state search.
constexpr double kPolishable = 2.0;  // tolerances

// Levels whose seam closes only with the segments through each other that are searched for a
// closed state without (nearest the asked fold first).
constexpr std::size_t kCollidingLevelsSearched = 2;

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
                                                         const SegmentPose& pose, double target,
                                                         bool band) {
    const bool keepPath = check == PathCheck::Frames;
    const int lastFrame = motion().keyFrames.back().frame;
    FinalState state;
    ShapeOptimizerOptions run = m_finalOptions;
    if (band) {
        run.meanFoldCentre = target;
    }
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
        finerOptions.meanFoldTolerance =
            band ? m_options.finalMeanFoldTolerance
                 : std::max(0.0, m_options.finalMeanFoldTolerance -
                                     std::abs(meanOf(finer.foldAngle) - target));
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
    m_closure = findSeamClosures(m_search, last.fold, m_finalOptions, closure, m_cancel, m_verify);
    const SeamClosureSearch& where = m_closure;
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

MotionGenerator::FinalState MotionGenerator::finalStateOf(const ClosedStateSearch& search) const {
    const ClosedStateCandidate& found = search.best;
    FinalState state;
    ShapeOptimization& shape = state.shape;
    shape.fold = found.fold;
    shape.pose = found.pose;
    shape.gapBefore = shape.gapAfter = found.gap;
    shape.maxGapBefore = shape.maxGapAfter = found.maxGap;
    shape.meanFoldBefore = shape.meanFoldAfter = found.meanFold;
    shape.rulingsValid = found.rulingsValid;
    shape.focalMargin = found.focalMargin;
    shape.collisionDepth = found.collisionDepth;
    shape.symmetryTurn = m_search.pattern().segmentAngle();
    shape.stopReason = ShapeStopReason::EvaluationLimit;
    shape.evaluations = search.evaluations;
    shape.seconds = search.seconds;
    // The seam as the local search reports it, at the sampling the state was judged at.
    const SegmentBuilder& judge = m_verify ? *m_verify : m_search;
    const SegmentShape built = judge.build(found.fold);
    const int samples = m_finalOptions.pose.gapSamples;
    shape.materialGapRms = measureGap(built, found.pose, judge.pattern().segmentCount(), samples,
                                      GapDefinition::Material)
                               .rms;
    shape.seam = fitSeam(built, samples, shape.symmetryTurn);
    shape.rulingCrossings = measureRulings(built).rulingCrossingCount();
    state.improved = true;
    return state;
}

// The global search of the final state (final_state_search.h) with its mean fold in [lowest,
// highest], preferring the design's fold, its path from the key before checked; from a closed
// state it finds, the final-state search goes on (it polishes the gap and the path).
bool MotionGenerator::closeWithin(FinalState& chosen, double designMean, double lowest,
                                  double highest, bool designersBand) {
    const KeyFrame& last = motion().keyFrames.back();
    ClosedStateSearchOptions global = m_options.closedStateSearch;
    global.lowestMeanFold = std::max(lowest, m_finalOptions.foldAngleMin);
    global.highestMeanFold = std::min(highest, m_finalOptions.foldAngleMax);
    global.preferredMeanFold = designMean;
    global.controlValues = last.fold.foldAngle.size();
    global.meanGapTolerance = m_options.meanGapTolerance;
    global.maxGapTolerance = m_options.maxGapTolerance;
    global.threads = m_options.threads;
    const auto path = pathPenalty(global.controlValues, true);
    global.pathPenalty = [path](const FoldParameters& fold) { return path(fold, 1); };
    if (m_options.progress) {
        global.progress = [this](int done, int planned) {
            m_options.progress(
                std::min(m_searchesDone * kPart + kPart * static_cast<long long>(done) / planned,
                         static_cast<long long>(m_total - 1)),
                m_total);
        };
    }
    say("searching mean folds of " + formatDegrees(global.lowestMeanFold) + "–" +
        formatDegrees(global.highestMeanFold) + " for a closed final state");
    const ClosedStateSearch found =
        searchClosedState(m_search, m_verify, m_finalOptions, global, m_cancel);
    ++m_searchesDone;
    {
        std::ostringstream what;
        what.precision(3);
        what << (found.best.closes ? "closed" : "no closed") << " state found (best: mean fold "
             << formatDegrees(found.best.meanFold) << ", mean gap " << found.best.gap << " mm, max "
             << found.best.maxGap << " mm" << (found.best.collisionDepth > 0.0 ? ", colliding" : "")
             << (found.best.pathValid ? "" : ", its path with invalid rulings") << ")";
        say(what.str());
    }
    m_searchedFrom = std::min(m_searchedFrom, global.lowestMeanFold);
    m_searchedTo = std::max(m_searchedTo, global.highestMeanFold);
    // A colliding state counts one tolerance more open.
    auto rank = [](const ClosedStateCandidate& c) {
        return c.openness + (c.collisionDepth > 0.0 ? 1.0 : 0.0);
    };
    if (!m_leastOpen || found.best.closes || rank(found.best) < rank(*m_leastOpen)) {
        m_leastOpen = found.best;
    }
    // A state just outside the tolerances (the global search ends near the closed set's edge)
    // is worth the local search too: it polishes the gap.
    const bool nearlyCloses = found.best.openness < kPolishable && found.best.rulingsValid &&
                              found.best.collisionDepth == 0.0;
    if (!(found.best.closes || nearlyCloses) || cancelled()) {
        return false;
    }
    const PathCheck check = m_options.finalKeepsPathValid ? PathCheck::Frames : PathCheck::None;
    // Within the designer's band the polish stays in it; elsewhere, near what was found.
    FinalState there = searchFinal(check, found.best.fold, found.best.pose,
                                   designersBand ? designMean : found.best.meanFold, designersBand);
    ++m_searchesDone;
    if (!closes(there) && !found.best.closes) {
        return false;
    }
    // The local search judges with its own weights (smoothness, staying near): when it lost the
    // closed state, the state as found is kept.
    FinalState closed = closes(there) ? std::move(there) : finalStateOf(found);
    closed.improved = true;
    closed = withValidFlatLimit(std::move(closed), found.best.fold, found.best.pose,
                                found.best.meanFold);
    closed.improved = true;
    if (designersBand && !m_options.finalKeepsPathValid &&
        pathPenalty(closed.shape.fold.foldAngle.size(), true)(closed.shape.fold, 1) > 0.0) {
        // Closed in the band, but the frames from the flat key to it have invalid rulings: a
        // graded fold with much torsion keeps its torsion-to-fold ratio down to small folds,
        // where the rulings cross, and the keys in between did not repair that on the sphere
        // guessed at 150° (closed at 147°: 32 invalid frames at the key-frame limit, where the
        // fold moved to 127° gives a motion within every tolerance). So the band's state is
        // searched again with its path valid; when that does not close, it is kept for the end
        // and the other searches go first.
        FinalState pathValid =
            searchFinal(PathCheck::Frames, closed.shape.fold, closed.shape.pose, designMean, true);
        ++m_searchesDone;
        if (!closes(pathValid)) {
            m_bandFallback = std::move(closed);
            return false;
        }
        closed = std::move(pathValid);
        closed.improved = true;
    }
    chosen = std::move(closed);
    return true;
}

std::vector<double> MotionGenerator::levelsClosingThroughEachOther(double designMean) const {
    std::vector<double> folds;
    for (const SeamClosureLevel& level : m_closure.levels) {
        if (level.seamCloses && !level.closes) {
            folds.push_back(level.meanFold);
        }
    }
    std::stable_sort(folds.begin(), folds.end(), [&](double a, double b) {
        return std::abs(a - designMean) < std::abs(b - designMean);
    });
    return folds;
}

std::string MotionGenerator::leastOpenReport() const {
    std::ostringstream out;
    out.precision(3);
    const ClosedStateCandidate& open = *m_leastOpen;
    out << "; searched over mean folds of " << formatDegrees(m_searchedFrom) << "–"
        << formatDegrees(m_searchedTo) << ", the least open state found (at a mean fold of "
        << formatDegrees(open.meanFold) << ") leaves a mean gap of " << open.gap << " mm, max "
        << open.maxGap << " mm";
    if (open.collisionDepth > 0.0) {
        out << ", its segments through each other " << open.collisionDepth << " mm deep";
    } else if (!open.rulingsValid) {
        out << ", with invalid rulings";
    }
    return out.str();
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
    const double band = m_options.finalMeanFoldTolerance;
    if (closes(chosen)) {
        chosen = withValidFlatLimit(std::move(chosen), last.fold, last.pose, designMean);
    } else if (!cancelled() &&
               closeWithin(chosen, designMean, designMean - band, designMean + band, true)) {
        // closed within the band: the fold stays where the designer asked
    } else if (!cancelled()) {
        const bool movedToALevel = moveToWhereTheSeamCloses(chosen, designMean);
        bool moved = movedToALevel;
        // Where the seam closes only with the segments through each other, a shape near that
        // fold may close without (the seam search does not see collisions): the nearest two such
        // levels are searched with the collisions counted, then the whole range.
        const std::vector<double> throughEachOther = levelsClosingThroughEachOther(designMean);
        const double around = m_options.seamClosure.levelStep;
        for (std::size_t k = 0;
             k < std::min<std::size_t>(kCollidingLevelsSearched, throughEachOther.size()) &&
             !moved && m_options.finalFoldMayMove && !cancelled();
             ++k) {
            moved = closeWithin(chosen, designMean, throughEachOther[k] - around,
                                throughEachOther[k] + around, false);
        }
        if (!moved && m_options.finalFoldMayMove && !cancelled()) {
            moved = closeWithin(chosen, designMean, m_options.seamClosure.lowestLevel,
                                m_finalOptions.foldAngleMax, false);
        }
        if (moved) {
            const double mean = meanOf(chosen.shape.fold.foldAngle);
            m_result.finalFoldMoved = std::abs(mean - designMean) > band + 1e-9;
            if (!m_result.finalFoldMoved) {
                m_result.seamClosure.clear();  // it closes near the asked fold after all
            } else if (!movedToALevel) {
                std::ostringstream out;
                out.precision(3);
                out << "a closed state found at a mean fold of " << formatDegrees(mean)
                    << " (asked " << formatDegrees(designMean) << "): mean gap "
                    << chosen.shape.gapAfter << " mm, max " << chosen.shape.maxGapAfter << " mm";
                m_result.seamClosure = out.str();
            }
        }
        if (!moved && m_bandFallback && !cancelled()) {
            // Nothing else closes: the band's closed state, though its path needs the keys.
            chosen = std::move(*m_bandFallback);
            moved = true;
            m_result.seamClosure.clear();
        }
        if (!moved && m_leastOpen) {
            m_result.seamClosure += leastOpenReport();
        }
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
