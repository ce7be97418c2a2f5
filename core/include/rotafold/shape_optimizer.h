#pragma once
// Shape optimisation of one frame (beyond the paper, whose conclusion asks for it): the fold
// angle and torsion at the control points, with the pose re-optimised for each candidate, are
// adjusted to close the material gap between neighbouring segments, subject to
//  - no ruling crossings inside the paper (and a margin before the rulings' focal points),
//  - fold angles within the user's bounds and torsion within ±torsionBound,
//  - the frame's mean fold angle held, so that the frame stays between its neighbours instead of
//    jumping towards the final state,
//  - smoothness along the crease: a regulariser on the second differences of the profiles,
//  - optionally no collisions between the segments.
// Derivative-free (nlopt's Subplex) on scaled variables; constraints by exact penalties whose
// status the result reports. Optionally a global phase first: start shapes spread over torsion
// levels and slopes, fold slopes and fold levels are measured, and local searches run from the
// best few of them in parallel; the result does not depend on the number of threads.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rotafold/collision.h"
#include "rotafold/fold_parameters.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/segment_builder.h"
#include "rotafold/segment_pose.h"

namespace rotafold {

struct ShapeOptimizerOptions {
    double foldAngleMin = 1.0 * 3.14159265358979323846 / 180.0;    // [rad]
    double foldAngleMax = 176.0 * 3.14159265358979323846 / 180.0;  // [rad]
    double torsionBound = 0.02;                                    // |τ| ≤ this [1/mm]
    bool holdMeanFoldAngle = true;
    // With holdMeanFoldAngle, the mean fold angle may move this far from the start's [rad]
    // (0: held exactly). The final state may use it; a frame between key frames holds it.
    double meanFoldTolerance = 0.0;
    // The band's centre [rad]; unset: the start's mean fold (a start outside the band is moved
    // into it).
    std::optional<double> meanFoldCentre;
    // Weight of Σ (Δ²ρ [deg])² + Σ (Δ²τ [1e-3/mm])² in mm of gap per unit.
    double smoothnessWeight = 1e-3;
    // Weight of the largest gap added to the mean gap in the objective (0: the mean alone).
    double maxGapWeight = 0.0;
    // Weight of the distance from the start, in the same units (keeps the frame recognisable).
    double stayNearWeight = 1e-4;
    // Rulings must stop this fraction of their length before their focal point (MATH.md §2).
    double focalMargin = 0.06;
    bool avoidCollisions = true;
    CollisionOptions collisions;  // what counts as a collision (contact tolerance)
    // Stop when the mean gap is below this [mm] (0: keep improving until converged).
    double targetGap = 0.0;
    int maxEvaluations = 1500;  // per local search
    // Levenberg–Marquardt iterations on the gap distances before each simplex search (0: none);
    // each costs two builds per control value and a warm pose optimisation.
    int leastSquaresIterations = 30;
    double maxSeconds = 60.0;
    // Global phase: this many start shapes (the start plus torsion levels and slopes, fold slopes
    // and, within meanFoldTolerance, fold levels, on a low-discrepancy grid) are measured before
    // the local search, which runs from the best `localStarts` of them, the start counted among
    // them. 0: the local search from the start alone.
    int globalSamples = 0;
    int localStarts = 1;
    // Threads for the global samples and the local searches (0: one per core). The result is the
    // same for every count: each local search is deterministic and the best wins, ties to the
    // earlier start. The threads that fewer local searches leave free work inside them (the
    // collision checks of phase 1's bests, the candidate penalty), with the same results.
    int threads = 1;
    // An extra constraint on a candidate that would become the best, as a penalty in mm of gap
    // (0: satisfied), e.g. that the frames interpolated towards the neighbouring key frames keep
    // valid rulings (the motion generator's). `threads`: how many the search leaves free for it
    // (1 or more); its value must not depend on them.
    // Must be safe to call from several threads at once when threads != 1.
    std::function<double(const FoldParameters& fold, int threads)> candidatePenalty;
    // Called after every evaluation with the count so far and the count planned (the global
    // samples plus maxEvaluations per local search); serialised when several threads search.
    std::function<void(int evaluations, int maxEvaluations)> progress;
    PoseOptimizerOptions pose = [] {
        PoseOptimizerOptions options;
        options.maxSeconds = 600.0;  // iteration limits bound the work: reproducible
        return options;
    }();

    void validate() const;  // throws InvalidInputError naming the bad option
};

enum class ShapeStopReason : unsigned char {
    Converged,        // the steps became smaller than the tolerance
    TargetReached,    // the mean gap fell below targetGap
    EvaluationLimit,  // maxEvaluations reached
    TimeLimit,        // maxSeconds reached
    Cancelled,        // the caller's flag
    NoImprovement,    // nothing better than the start was found (the start is returned)
};
std::string toString(ShapeStopReason reason);

struct ShapeOptimization {
    FoldParameters fold;  // the best shape found (the start when nothing was better)
    SegmentPose pose;     // its optimised pose (gauge fixed)
    double gapBefore = 0.0, maxGapBefore = 0.0;        // the start, its pose optimised [mm]
    double gapAfter = 0.0, maxGapAfter = 0.0;          // [mm]
    double meanFoldBefore = 0.0, meanFoldAfter = 0.0;  // [rad]
    // Constraint status of the result.
    int rulingCrossings = 0;
    bool rulingsValid = true;  // SegmentMetrics::valid()
    double focalMargin = 0.0;
    bool foldWithinBounds = true;
    double collisionDepth = 0.0;  // [mm]; 0 without collisions (or when not checked)
    // The result's material gap RMS at its pose [mm], and how its boundary creases fit each
    // other (fitSeam(), gap.h: the least RMS any pose could give, and the screw between them).
    double materialGapRms = 0.0;
    SeamFit seam;
    double symmetryTurn = 0.0;  // 2π/N, the turn a closed seam's boundary creases meet by [rad]
    // When the seam's turn binds: the nearest mean fold at which the result's profile, raised or
    // lowered by a constant, meets by 2π/N (within the fold bounds), and the seam bound there
    // [rad, mm]; none when no level does.
    std::optional<double> closingMeanFold;
    double closingSeamBound = 0.0;
    int evaluations = 0;
    int leastSquaresBuilds = 0;  // segment builds of the least-squares stages
    double seconds = 0.0;
    ShapeStopReason stopReason = ShapeStopReason::Converged;
    // The global phase: start shapes measured, local searches run, which one won (0: the start).
    int globalSamples = 0, localSearches = 1, winningStart = 0;
    // The constraints the result sits on (they stop the gap from closing further): "rulings"
    // (focal margin at its bound or crossings), "collisions" (the best shape ignoring them
    // collides), "fold bounds", "mean fold" (held, or at the edge of its tolerance), "the seam"
    // (the pose is within a quarter of the seam bound), "the seam's turn" (the boundary creases
    // meet by a turn more than 1° from 2π/N): only another shape closes further.
    std::vector<std::string> binding;

    bool constraintsMet(const ShapeOptimizerOptions& options) const;
    std::string summary() const;  // one line: gaps, constraints, why it stopped
};

// `builder` is the sampling the search runs at (e.g. the editing sampling). The rulings and
// collisions of a candidate that would become the best are checked again at `verification`'s
// sampling when given (e.g. the export sampling: coarse samples miss crossings between them, and
// a search drives the shape right up to its constraints), and the result's status is reported
// at that sampling. Throws InvalidInputError for bad options or a bad start.
ShapeOptimization optimiseShape(const SegmentBuilder& builder, const FoldParameters& start,
                                const SegmentPose& startPose,
                                const ShapeOptimizerOptions& options = {},
                                const std::atomic<bool>* cancel = nullptr,
                                const SegmentBuilder* verification = nullptr);

}  // namespace rotafold
