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
// status the result reports.

#include <atomic>
#include <functional>
#include <string>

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
    // Weight of Σ (Δ²ρ [deg])² + Σ (Δ²τ [1e-3/mm])² in mm of gap per unit.
    double smoothnessWeight = 1e-3;
    // Weight of the largest gap added to the mean gap in the objective (0: the mean alone).
    double maxGapWeight = 0.0;
    // Weight of the distance from the start, in the same units (keeps the frame recognisable).
    double stayNearWeight = 1e-4;
    // Rulings must stop this fraction of their length before their focal point (math.md §2).
    double focalMargin = 0.06;
    bool avoidCollisions = true;
    CollisionOptions collisions;  // what counts as a collision (contact tolerance)
    // Stop when the mean gap is below this [mm] (0: keep improving until converged).
    double targetGap = 0.0;
    int maxEvaluations = 1500;
    double maxSeconds = 60.0;
    // An extra constraint on a candidate that would become the best, as a penalty in mm of gap
    // (0: satisfied), e.g. that the frames interpolated towards the neighbouring key frames keep
    // valid rulings (the motion generator's).
    std::function<double(const FoldParameters& fold)> candidatePenalty;
    // Called after every evaluation with the count so far and maxEvaluations.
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
    int evaluations = 0;
    double seconds = 0.0;
    ShapeStopReason stopReason = ShapeStopReason::Converged;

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
