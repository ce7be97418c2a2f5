#pragma once
// Generate Motion's stages (internal to the core; MATH.md §10, motion generation). generateMotion()
// runs them in order:
//   1. optimiseFinalState()     the final key's shape and pose: its seam closed, or the fold
//                               moved to where it closes (motion_generator_final.cpp);
//   2. addKeyFramesWhereNeeded() a key frame with an optimised shape at the worst frame, until
//                               every frame is within tolerance or the key-frame limit is
//                               reached (there: exchanges and collision refinements);
//   3. keepTheBestAtTheLimit()  the best motion seen at the limit;
//   4. removeUnneededKeyFrames() the keys whose absence keeps every frame acceptable;
//   5. measureTheResult()       every frame of the result judged, the misses listed.
// The state the stages share is the generator's members; each stage says what it changes.

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/seam_closure.h"
#include "rotafold/segment_builder.h"
#include "rotafold/shape_optimizer.h"

namespace rotafold::generation {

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

double meanOf(const std::vector<double>& values);
// The gap the tolerances judge: the paper's metric or the material gap (the option).
const GapMetrics& judgedGap(const FrameEvaluation& e, const MotionGenerationOptions& options);
Violation violation(const FrameResult& frame, const MotionGenerationOptions& options);

class MotionGenerator {
public:
    MotionGenerator(const Project& project, const MotionGenerationOptions& requested,
                    const std::atomic<bool>* cancel,
                    const std::function<void(const std::string&)>& report);
    MotionGenerator(const MotionGenerator&) = delete;  // its callbacks hold `this`
    MotionGenerator& operator=(const MotionGenerator&) = delete;

    MotionGeneration run();

private:
    using Clock = std::chrono::steady_clock;

    // ---- The stages ---------------------------------------------------------------------------
    void optimiseFinalState();
    void addKeyFramesWhereNeeded();
    void keepTheBestAtTheLimit();
    void removeUnneededKeyFrames();
    void measureTheResult();

    // ---- Judging frames and motions -----------------------------------------------------------
    void say(const std::string& stage) const;
    bool cancelled() const { return m_cancel && m_cancel->load(); }
    Project& motion() { return m_result.project; }
    // The interpolated frame that is worst (−1 when all are acceptable), and how it is.
    int worstFrame(const MotionEvaluator& evaluator, Violation& worst) const;
    // How far the whole motion is from acceptable: the sum of its frames' severities.
    double score(const MotionEvaluator& evaluator) const;
    // A candidate's frames `first` alone, evaluated before the others (where a removed key
    // was: most removals fail there, and then the rest need not be evaluated): the sum of their
    // severities, a lower bound of the candidate's score.
    double severityOfFirst(const Project& candidate, const std::vector<int>& first);
    bool acceptable(const Project& candidate, const std::vector<int>& first);
    // The penalty of a key candidate at `frame` for the frames interpolated between it and its
    // neighbouring keys (see the definition).
    double intervalPenalty(const FoldParameters& candidate, int frame,
                           const std::vector<KeyFrame>& neighbours,
                           const MotionEvaluator* posesFrom, int threads,
                           bool framesBetween = true) const;

    // ---- At the key-frame limit ---------------------------------------------------------------
    // Removes the added key whose absence scores best, if it scores no worse than `current`.
    bool freeOneKey(double current);
    // Re-optimises a key next to a colliding frame with the collisions of the frames it
    // interpolates counted too; true when the motion's score improved.
    bool refineKeyNear(int frame, const MotionEvaluator& evaluator, double current);
    // One key frame added at `frame` (the worst); false when the generation stops there.
    bool addKeyFrameAt(int frame, const Violation& worst, const MotionEvaluator& evaluator);

    // ---- The final state (motion_generator_final.cpp) -----------------------------------------
    struct FinalState {
        ShapeOptimization shape;
        std::vector<MotionGenerationStep> steps;
        bool improved = false;
    };
    // PathCheck::Frames: the frames interpolated from the key before must keep valid rulings,
    // and so must the flat key's limit rulings, which the final shape sets (MATH.md §2.3);
    // FlatLimit: those limit rulings alone; None: neither.
    enum class PathCheck { None, FlatLimit, Frames };
    double openness(const ShapeOptimization& shape) const;
    bool seamOpen(const ShapeOptimization& shape) const;
    bool closes(const FinalState& state) const;
    std::function<double(const FoldParameters&, int)> pathPenalty(std::size_t controls,
                                                                  bool framesBetween) const;
    // `band`: hold the mean fold within the final tolerance of the target (else of the start).
    FinalState searchFinal(PathCheck check, const FoldParameters& from, const SegmentPose& pose,
                           double target, bool band = false);
    FinalState withValidFlatLimit(FinalState state, const FoldParameters& from,
                                  const SegmentPose& pose, double target);
    // The seam-closure levels tried in turn; true when the final state was moved to one.
    bool moveToWhereTheSeamCloses(FinalState& chosen, double designMean);
    // A global search for a closed state with its mean fold in [lowest, highest], then the
    // final-state search from what it found; true when the final state closes there.
    // `designersBand`: [lowest, highest] is the band around the design's fold (the polish stays
    // in it, and a closed state whose path is invalid is kept for last).
    bool closeWithin(FinalState& chosen, double designMean, double lowest, double highest,
                     bool designersBand);
    // The mean folds of the seam-closure levels whose seam closes only with the segments through
    // each other, nearest the design's first.
    std::vector<double> levelsClosingThroughEachOther(double designMean) const;
    // The final state as the global search found it (when the local search from it lost it).
    FinalState finalStateOf(const ClosedStateSearch& search) const;

    // ---- Shared state -------------------------------------------------------------------------
    const std::atomic<bool>* m_cancel;
    std::function<void(const std::string&)> m_report;
    MotionGenerationOptions m_options;
    Clock::time_point m_began;
    MotionGeneration m_result;       // its project is the motion being generated
    SegmentBuilder m_search;         // the shape searches' sampling (editing)
    SegmentBuilder m_verification;   // the export sampling
    const SegmentBuilder* m_verify;  // the verification builder when verified, else none
    // Progress in parts of a thousand per key search.
    static constexpr int kPart = 1000;
    int m_total;
    int m_searchesDone = 0;
    ShapeOptimizerOptions m_shapeOptions;  // every key search's
    ShapeOptimizerOptions m_finalOptions;  // the final state's
    MotionEvaluationOptions m_evaluation;  // how every frame is judged
    // Two evaluators that keep their frames between calls: `main` follows the motion, `scratch`
    // the candidates tried against it. An evaluator recomputes only the frames whose inputs
    // changed since its last call (those up to the keys around an edit), with results equal to a
    // full evaluation's, so a key added or removed costs its interval, not the whole motion.
    MotionEvaluator m_main, m_scratch;
    // At the key-frame limit an added key that no longer helps (later keys took over its work)
    // is removed to make room for one where it is needed; the best motion seen at the limit is
    // kept, and the number of such exchanges is bounded.
    Project m_best;
    double m_bestScore = std::numeric_limits<double>::infinity();
    std::vector<MotionGenerationStep> m_bestSteps;
    std::vector<int> m_bestRemoved;
    int m_exchanges = 0;
    double m_scoreAtLastExchange = std::numeric_limits<double>::infinity();
    int m_lastAddedFrame = -1;
    int m_refinements = 0;
    bool m_finalStateOpen = false;  // beyond what key frames in between can repair
    // The least open state the global searches found (for the report when nothing closes).
    std::optional<ClosedStateCandidate> m_leastOpen;
    SeamClosureSearch m_closure;  // where the seam closes, when it was looked for
    // A state that closes in the band but whose path from the flat key has invalid rulings: taken
    // when no other search closes.
    std::optional<FinalState> m_bandFallback;
    double m_searchedFrom = std::numeric_limits<double>::infinity();  // their mean folds [rad]
    double m_searchedTo = -std::numeric_limits<double>::infinity();
    // "; searched …: the least open state …" for the report.
    std::string leastOpenReport() const;
};

}  // namespace rotafold::generation
