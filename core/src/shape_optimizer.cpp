#include "rotafold/shape_optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <sstream>

#include "rotafold/collision.h"
#include "rotafold/error.h"
#include "rotafold/metrics.h"

namespace rotafold {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr double kTorsionUnit = 1e-3;  // the torsion variables are in 1e-3 /mm
// Penalties, in millimetres of gap: a constraint broken costs more than any gap it could save.
constexpr double kInvalidRulings = 5.0;
constexpr double kPerCrossing = 0.1;
constexpr double kFocalMarginWeight = 20.0;
constexpr double kBoundWeight = 10.0;  // per degree outside the fold bounds
constexpr double kCollision = 2.0;
constexpr double kCollisionDepthWeight = 200.0;
constexpr double kUnbuildable = 1e3;

using Clock = std::chrono::steady_clock;

double secondDifferences(const double* values, std::size_t count) {
    double sum = 0.0;
    for (std::size_t j = 1; j + 1 < count; ++j) {
        const double d = values[j - 1] - 2.0 * values[j] + values[j + 1];
        sum += d * d;
    }
    return sum;
}

struct Candidate {
    // Gap, regulariser and every penalty but the collisions', which are kept apart because the
    // search runs without them first (see optimiseShape).
    double cost = std::numeric_limits<double>::infinity();
    double collisionPenalty = 0.0;
    bool collisionFree = false;  // checked (or not asked for) and none found
    std::vector<double> y;       // ρ [deg] then τ [1e-3/mm], the mean held
    SegmentPose pose;
    double gap = 0.0, maxGap = 0.0;

    double total() const { return cost + collisionPenalty; }
};

class Problem {
public:
    Problem(const SegmentBuilder& builder, const SegmentBuilder* verification,
            const FoldParameters& start, const SegmentPose& pose,
            const ShapeOptimizerOptions& options, const std::atomic<bool>* cancel)
        : m_builder(builder),
          m_verification(verification),
          m_options(options),
          m_cancel(cancel),
          m_foldCount(start.foldAngle.size()),
          m_startPose(pose),
          m_poseOptimizer(options.pose),
          m_began(Clock::now()) {
        for (double rho : start.foldAngle) {
            m_x0.push_back(rho * kDegrees);
        }
        for (double tau : start.torsion) {
            m_x0.push_back(tau / kTorsionUnit);
        }
        m_targetMean = meanFold(m_x0);
    }

    const std::vector<double>& start() const { return m_x0; }
    std::size_t foldCount() const { return m_foldCount; }
    int evaluations() const { return m_evaluations; }
    bool targetReached() const { return m_targetReached; }
    // The best candidate of the current phase's objective, and the best free of collisions.
    const Candidate& best() const { return m_best; }
    const Candidate& bestCollisionFree() const { return m_bestFree; }
    // Phase 2: collisions count in the objective; the search goes on from the best so far.
    void countCollisions() {
        m_countCollisions = true;
        if (std::isfinite(m_bestFree.cost) && m_bestFree.total() <= m_best.total()) {
            m_best = m_bestFree;
        }
    }

    double meanFold(const std::vector<double>& x) const {
        double sum = 0.0;
        for (std::size_t j = 0; j < m_foldCount; ++j) {
            sum += x[j];
        }
        return sum / static_cast<double>(m_foldCount);
    }

    // The candidate with the start's mean fold angle (a shift of every ρ).
    std::vector<double> held(const std::vector<double>& x) const {
        std::vector<double> y = x;
        if (m_options.holdMeanFoldAngle) {
            const double shift = m_targetMean - meanFold(x);
            for (std::size_t j = 0; j < m_foldCount; ++j) {
                y[j] += shift;
            }
        }
        return y;
    }

    FoldParameters foldOf(const std::vector<double>& y) const {
        FoldParameters fold;
        fold.foldAngle.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(m_foldCount));
        fold.torsion.assign(y.begin() + static_cast<std::ptrdiff_t>(m_foldCount), y.end());
        const double lo = m_options.foldAngleMin * kDegrees, hi = m_options.foldAngleMax * kDegrees;
        for (double& rho : fold.foldAngle) {
            rho = std::clamp(rho, lo, hi) / kDegrees;  // built within bounds, penalised outside
        }
        for (double& tau : fold.torsion) {
            tau *= kTorsionUnit;
        }
        return fold;
    }

    double boundViolation(const std::vector<double>& y) const {
        const double lo = m_options.foldAngleMin * kDegrees, hi = m_options.foldAngleMax * kDegrees;
        double violation = 0.0;
        for (std::size_t j = 0; j < m_foldCount; ++j) {
            violation += std::max(0.0, lo - y[j]) + std::max(0.0, y[j] - hi);
        }
        return violation;
    }

    double regulariser(const std::vector<double>& y) const {
        const double smooth = secondDifferences(y.data(), m_foldCount) +
                              secondDifferences(y.data() + m_foldCount, y.size() - m_foldCount);
        double near = 0.0;
        for (std::size_t j = 0; j < y.size(); ++j) {
            near += (y[j] - m_x0[j]) * (y[j] - m_x0[j]);
        }
        return m_options.smoothnessWeight * smooth + m_options.stayNearWeight * near;
    }

    // The constraint penalty of a built shape.
    double rulingPenalty(const SegmentMetrics& metrics) const {
        double penalty = 0.0;
        if (!metrics.valid()) {
            penalty += kInvalidRulings + kPerCrossing * metrics.rulingCrossingCount() +
                       kPerCrossing * metrics.focal.violations;
        }
        if (metrics.focal.margin < m_options.focalMargin) {
            penalty += kFocalMarginWeight * (m_options.focalMargin - metrics.focal.margin);
        }
        return penalty;
    }

    double evaluate(const std::vector<double>& x) {
        ++m_evaluations;
        if (m_options.progress) {
            m_options.progress(std::min(m_evaluations, m_options.maxEvaluations),
                               m_options.maxEvaluations);
        }
        if ((m_cancel && m_cancel->load()) ||
            std::chrono::duration<double>(Clock::now() - m_began).count() > m_options.maxSeconds) {
            throw nlopt::forced_stop();
        }
        const std::vector<double> y = held(x);
        double cost = kBoundWeight * boundViolation(y) + regulariser(y);
        try {
            m_builder.build(foldOf(y), {}, m_shape);
        } catch (const Error&) {
            return kUnbuildable + cost;
        }
        cost += rulingPenalty(measureSegment(m_shape));
        // The objective this phase compares: collisions count only in phase 2.
        auto objective = [&](const Candidate& c) { return m_countCollisions ? c.total() : c.cost; };
        if (cost >= objective(m_best)) {
            return cost;  // cannot win even with no gap: skip the pose optimisation
        }
        const PoseOptimization pose =
            m_poseOptimizer.optimize(m_shape, m_builder.pattern(), m_startPose);
        cost += pose.gapAfter + m_options.maxGapWeight * pose.maxGapAfter;
        // A candidate that would be the best is checked in full: its rulings at the verification
        // sampling, the caller's constraint, its collisions.
        const SegmentShape* checked = &m_shape;
        if (cost < objective(m_best) && m_verification) {
            try {
                m_verification->build(foldOf(y), {}, m_verifiedShape);
                checked = &m_verifiedShape;
                cost += rulingPenalty(measureSegment(m_verifiedShape));
            } catch (const Error&) {
                cost += kUnbuildable;
            }
        }
        if (cost < objective(m_best) && m_options.candidatePenalty) {
            cost += m_options.candidatePenalty(foldOf(y));
        }
        if (cost >= objective(m_best)) {
            return cost;
        }
        Candidate candidate{cost, 0.0, true, y, pose.pose, pose.gapAfter, pose.maxGapAfter};
        if (m_options.avoidCollisions) {
            const CollisionReport collisions = findCollisions(
                *checked, pose.pose, m_builder.pattern().segmentCount(), m_options.collisions);
            if (!collisions.empty()) {
                candidate.collisionFree = false;
                candidate.collisionPenalty =
                    kCollision + kCollisionDepthWeight * collisions.maxDepth;
            }
        }
        if (candidate.collisionFree && candidate.cost < m_bestFree.cost) {
            m_bestFree = candidate;
        }
        const double value = objective(candidate);
        if (value < objective(m_best)) {
            m_best = candidate;
            if (candidate.collisionFree && m_options.targetGap > 0.0 &&
                pose.gapAfter <= m_options.targetGap &&
                cost - regulariser(y) <=
                    pose.gapAfter + m_options.maxGapWeight * pose.maxGapAfter + 1e-12) {
                m_targetReached = true;  // constraints met (no penalty) and the gap small enough
                throw nlopt::forced_stop();
            }
        }
        return value;
    }

private:
    const SegmentBuilder& m_builder;
    const SegmentBuilder* m_verification;
    const ShapeOptimizerOptions& m_options;
    const std::atomic<bool>* m_cancel;
    std::size_t m_foldCount;
    SegmentPose m_startPose;
    PoseOptimizer m_poseOptimizer;
    Clock::time_point m_began;
    std::vector<double> m_x0;
    double m_targetMean = 0.0;
    SegmentShape m_shape, m_verifiedShape;
    Candidate m_best, m_bestFree;
    bool m_countCollisions = false;
    int m_evaluations = 0;
    bool m_targetReached = false;
};

}  // namespace

void ShapeOptimizerOptions::validate() const {
    const double limit = std::numbers::pi;
    if (!(std::isfinite(foldAngleMin) && std::isfinite(foldAngleMax) &&
          foldAngleMin < foldAngleMax && foldAngleMin > -limit && foldAngleMax < limit)) {
        throw InvalidInputError(
            "the fold-angle bounds must be finite, lower < upper, inside "
            "(−180°, 180°)");
    }
    if (!(torsionBound > 0.0 && torsionBound <= 1.0)) {
        throw InvalidInputError("the torsion bound must be in (0, 1] /mm");
    }
    for (double weight : {smoothnessWeight, stayNearWeight, maxGapWeight, focalMargin, targetGap}) {
        if (!(std::isfinite(weight) && weight >= 0.0)) {
            throw InvalidInputError(
                "the smoothness, stay-near and largest-gap weights, the focal margin and the "
                "target gap must be finite and not negative");
        }
    }
    if (maxEvaluations < 1 || !(maxSeconds > 0.0)) {
        throw InvalidInputError("the evaluation and time limits must be positive");
    }
    pose.validate();
    collisions.validate();
}

std::string toString(ShapeStopReason reason) {
    switch (reason) {
        case ShapeStopReason::Converged:
            return "converged";
        case ShapeStopReason::TargetReached:
            return "target gap reached";
        case ShapeStopReason::EvaluationLimit:
            return "evaluation limit";
        case ShapeStopReason::TimeLimit:
            return "time limit";
        case ShapeStopReason::Cancelled:
            return "cancelled";
        case ShapeStopReason::NoImprovement:
            return "no improvement on the start";
    }
    return "converged";
}

bool ShapeOptimization::constraintsMet(const ShapeOptimizerOptions& options) const {
    return rulingsValid && rulingCrossings == 0 && foldWithinBounds &&
           focalMargin >= options.focalMargin &&
           (!options.avoidCollisions || collisionDepth == 0.0);
}

std::string ShapeOptimization::summary() const {
    std::ostringstream out;
    out.precision(4);
    out << "mean gap " << gapBefore << " → " << gapAfter << " mm (max " << maxGapBefore << " → "
        << maxGapAfter << "), mean fold " << meanFoldBefore * kDegrees << " → "
        << meanFoldAfter * kDegrees << "°, " << rulingCrossings << " crossing(s), rulings "
        << (rulingsValid ? "valid" : "invalid") << ", focal margin " << focalMargin
        << (collisionDepth > 0.0 ? ", collisions " : ", no collisions");
    if (collisionDepth > 0.0) {
        out << collisionDepth << " mm deep";
    }
    out << "; " << evaluations << " evaluations in " << seconds << " s, " << toString(stopReason);
    return out.str();
}

ShapeOptimization optimiseShape(const SegmentBuilder& builder, const FoldParameters& start,
                                const SegmentPose& startPose, const ShapeOptimizerOptions& options,
                                const std::atomic<bool>* cancel,
                                const SegmentBuilder* verification) {
    options.validate();
    start.validate();
    const auto began = Clock::now();
    ShapeOptimization result;
    if (start.isFlat()) {
        // The flat sheet is closed by definition (its rulings come from the path tangent, §2.3).
        result.fold = start;
        result.pose = startPose;
        result.stopReason = ShapeStopReason::NoImprovement;
        return result;
    }
    Problem problem(builder, verification, start, startPose, options, cancel);
    const std::vector<double>& x0 = problem.start();
    // The start, measured like every candidate: the reference the result must beat.
    ShapeStopReason stop = ShapeStopReason::Converged;
    bool search = true;
    try {
        problem.evaluate(x0);
    } catch (const nlopt::forced_stop&) {
        stop =
            problem.targetReached() ? ShapeStopReason::TargetReached : ShapeStopReason::Cancelled;
        search = false;
    }
    const Candidate startBest = problem.best();
    const double startCost = startBest.total();
    result.gapBefore = startBest.gap;
    result.maxGapBefore = startBest.maxGap;
    if (stop == ShapeStopReason::Cancelled && !std::isfinite(startBest.cost)) {
        result.fold = start;
        result.pose = startPose;
        result.evaluations = problem.evaluations();
        result.stopReason = stop;
        return result;
    }
    std::vector<double> lower(x0.size(), -HUGE_VAL), upper(x0.size(), HUGE_VAL);
    std::vector<double> step(x0.size());
    for (std::size_t j = 0; j < x0.size(); ++j) {
        const bool fold = j < problem.foldCount();
        step[j] = fold ? 2.0 : 0.5;  // 2°, 0.5e-3 /mm
        if (!fold) {
            lower[j] = -options.torsionBound / kTorsionUnit;
            upper[j] = options.torsionBound / kTorsionUnit;
        }
    }
    // One Subplex run from x with at most `evaluations` evaluations; false when it was stopped.
    auto runPhase = [&](std::vector<double> x, int evaluations) {
        nlopt::opt solver(nlopt::LN_SBPLX, static_cast<unsigned>(x0.size()));
        solver.set_lower_bounds(lower);
        solver.set_upper_bounds(upper);
        solver.set_initial_step(step);
        solver.set_xtol_abs(1e-4);
        solver.set_maxeval(std::max(1, evaluations));
        solver.set_min_objective(
            [](const std::vector<double>& v, std::vector<double>&, void* data) {
                return static_cast<Problem*>(data)->evaluate(v);
            },
            &problem);
        for (std::size_t j = problem.foldCount(); j < x.size(); ++j) {
            x[j] = std::clamp(x[j], lower[j], upper[j]);
        }
        double value = 0.0;
        try {
            const nlopt::result code = solver.optimize(x, value);
            stop = code == nlopt::MAXEVAL_REACHED ? ShapeStopReason::EvaluationLimit
                                                  : ShapeStopReason::Converged;
        } catch (const nlopt::forced_stop&) {
            stop = problem.targetReached()      ? ShapeStopReason::TargetReached
                   : (cancel && cancel->load()) ? ShapeStopReason::Cancelled
                                                : ShapeStopReason::TimeLimit;
            return false;
        } catch (const nlopt::roundoff_limited&) {
            stop = ShapeStopReason::Converged;
        }
        return true;
    };
    if (search && startBest.maxGap > 0.0) {
        // Phase 1 ignores collisions: their penalty is a cliff the simplex does not cross, and
        // shapes on the far side of a colliding region are often free again (frame 100 of the
        // example: 0.62 → 0.55 mm with collisions in the objective, 0.051 mm collision-free
        // without). Phase 2 counts them, from phase 1's best, when that best still collides.
        const int phase1 =
            options.avoidCollisions ? options.maxEvaluations * 2 / 3 : options.maxEvaluations;
        const bool completed = runPhase(x0, phase1);
        if (completed && options.avoidCollisions && !problem.best().collisionFree) {
            const std::vector<double> from = problem.best().y;
            problem.countCollisions();
            runPhase(from, options.maxEvaluations - problem.evaluations());
        }
    }
    // The result: the best free of collisions unless a colliding one is better in total (it
    // then carries the other penalties' cost too, e.g. nothing free had valid rulings).
    const Candidate& phaseBest = problem.best();
    const Candidate& free = problem.bestCollisionFree();
    const Candidate& best =
        std::isfinite(free.cost) && free.total() <= phaseBest.total() + 1e-12 ? free : phaseBest;
    const bool improved = best.total() < startCost - 1e-12;
    if (!improved && stop != ShapeStopReason::Cancelled && stop != ShapeStopReason::TargetReached) {
        stop = ShapeStopReason::NoImprovement;
    }
    // The result, measured once more in full (the start itself when nothing beat it).
    const Candidate& chosen = improved ? best : startBest;
    const std::vector<double>& chosenY = chosen.y.empty() ? x0 : chosen.y;  // start unbuildable
    result.fold = improved ? problem.foldOf(best.y) : start;
    result.pose = chosen.pose;
    result.gapAfter = chosen.gap;
    result.maxGapAfter = chosen.maxGap;
    result.meanFoldBefore = problem.meanFold(x0) / kDegrees;
    result.meanFoldAfter = problem.meanFold(chosenY) / kDegrees;
    result.foldWithinBounds = problem.boundViolation(chosenY) == 0.0;
    const SegmentShape shape = (verification ? *verification : builder).build(result.fold);
    const SegmentMetrics metrics = measureSegment(shape);
    result.rulingCrossings = metrics.rulingCrossingCount();
    result.rulingsValid = metrics.valid();
    result.focalMargin = metrics.focal.margin;
    if (options.avoidCollisions) {
        const CollisionReport collisions = findCollisions(
            shape, result.pose, builder.pattern().segmentCount(), options.collisions);
        result.collisionDepth = collisions.empty() ? 0.0 : collisions.maxDepth;
    }
    result.evaluations = problem.evaluations();
    result.seconds = std::chrono::duration<double>(Clock::now() - began).count();
    result.stopReason = stop;
    return result;
}

}  // namespace rotafold
