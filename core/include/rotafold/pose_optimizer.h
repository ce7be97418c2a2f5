#pragma once
// Optimises the pose of segment 0 so that its boundary crease B+ meets the neighbour's B−
// (MATH.md §5.3–§5.5): Levenberg–Marquardt on the K gap distances over the 4 pose degrees of
// freedom that matter under the symmetry, then a polish of the mean gap with nlopt.

#include <optional>
#include <string>

#include "rotafold/gap.h"
#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

enum class PoseConstraint : unsigned char {
    Free,        // (a, b, tx, ty): the paper's 4-DoF optimum; the apex may sit off the axis
    ApexOnAxis,  // (a, b) with t_xy = −(R X_0)_xy: the sheet centre stays on the symmetry axis
};

enum class PoseStart : unsigned char {
    Given,      // the caller's pose (the previous or neighbouring key frame's)
    Identity,   // the flat-state pose
    ScrewAxis,  // the screw axis of the Kabsch motion B− → B+ (gated, §5.5)
};

enum class PoseStopReason : unsigned char {
    Converged,       // step or improvement below the tolerance
    IterationLimit,  // maxIterations reached
    TimeLimit,       // maxSeconds reached
    NoImprovement,   // no start improved on the given pose, which is returned (gauge fixed)
    AlreadyClosed,   // the given pose already has (numerically) zero gap, e.g. the flat state
};

struct PoseOptimizerOptions {
    int gapSamples = 100;  // K of MATH.md §5.2
    GapDefinition definition = GapDefinition::PointToPolyline;
    PoseConstraint constraint = PoseConstraint::Free;
    // Also optimise from the identity and the screw-axis guess (both branches, open and
    // closed), not only from the given pose; the best result wins. A start whose least-squares
    // stage ends in the basin of an earlier one is not polished again.
    bool tryAllStarts = true;
    bool polishMean = true;       // after least squares, minimise the mean itself (nlopt)
    int maxIterations = 200;      // per start and stage: LM iterations, polish evaluations
    double maxSeconds = 2.0;      // wall-clock budget of one optimize() call
    double stepTolerance = 1e-8;  // on the reduced parameters [rad, mm]
    double gapTolerance = 1e-9;   // relative change of the objective
    // The screw-axis guess is used only when its angle is this close to 2π/N [rad] (§5.5).
    double screwAngleGate = 20.0 * 3.14159265358979323846 / 180.0;

    void validate() const;  // throws InvalidInputError naming the bad option
};

struct PoseOptimization {
    SegmentPose pose;                    // gauge fixed (§5.3)
    ReducedPose reduced;                 // (a, b, tx, ty) of `pose`
    double gapBefore = 0.0;              // mean gap of the given pose [mm]
    double gapAfter = 0.0;               // mean gap of `pose` [mm]
    double maxGapAfter = 0.0;            // [mm]
    double apexAxisDistance = 0.0;       // distance of the posed apex from the symmetry axis [mm]
    int iterations = 0;                  // over all starts
    int evaluations = 0;                 // gap evaluations over all starts
    PoseStart start = PoseStart::Given;  // the start the result came from
    PoseStopReason stopReason = PoseStopReason::Converged;
};

std::string toString(PoseStopReason reason);
std::string toString(PoseStart start);

// The screw-axis initial guess of §5.5, or nothing when its angle is outside the gate. Where both
// boundary creases are straight, Kabsch's axis is undetermined; the fit among those turned about
// their line that is nearest a closed seam's screw gives it (fitSeam, gap.h).
std::optional<SegmentPose> screwAxisGuess(const GapEvaluator& samples, double angleGate);

// Stateful so that repeated calls (dragging, every frame of a motion) reuse their buffers.
// Not thread-safe: use one optimiser per thread.
class PoseOptimizer {
public:
    explicit PoseOptimizer(PoseOptimizerOptions options = {});
    const PoseOptimizerOptions& options() const { return m_options; }
    void setOptions(const PoseOptimizerOptions& options);

    // Never returns a pose with a larger mean gap than `start`. Throws InvalidInputError when the
    // shape has no boundary creases.
    PoseOptimization optimize(const SegmentShape& shape, const CreasePattern& pattern,
                              const SegmentPose& start);

private:
    struct Run;
    // `earlier`: the runs from the starts before this one (a shared basin is not polished again).
    Run runFrom(const ReducedPose& start, double deadline, const std::vector<Run>& earlier);

    PoseOptimizerOptions m_options;
    GapEvaluator m_evaluator;
    GapEvaluator::Jacobian m_jacobian;  // ∂d/∂(a, b, tx, ty) from the evaluator
    struct Buffers {                    // the solver's, in the free parameters
        Eigen::MatrixXd jacobian;
        Eigen::VectorXd residual, trialResidual;
    } m_buffers;
    Eigen::Vector3d m_apex = Eigen::Vector3d::Zero();
    double m_lengthScale = 1.0;  // [mm], the boundary crease length
    int m_evaluations = 0;
};

}  // namespace rotafold
