#include "rotafold/shape_optimizer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <numbers>
#include <sstream>

#include "rotafold/collision.h"
#include "rotafold/error.h"
#include "rotafold/metrics.h"
#include "rotafold/parallel.h"
#include "shape_penalties.h"

namespace rotafold {

namespace {

using detail::kBoundWeight;
using detail::kDegrees;
using detail::kTorsionUnit;
using detail::kUnbuildable;
using detail::secondDifferences;
constexpr double kCollision = 2.0;
constexpr double kCollisionDepthWeight = 200.0;

using Clock = std::chrono::steady_clock;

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
            const ShapeOptimizerOptions& options, const std::atomic<bool>* cancel,
            int innerThreads = 1)
        : m_builder(builder),
          m_verification(verification),
          m_options(options),
          m_cancel(cancel),
          m_foldCount(start.foldAngle.size()),
          m_startPose(pose),
          m_poseOptimizer(options.pose),
          m_began(Clock::now()),
          m_innerThreads(std::max(1, innerThreads)),
          m_settlingShapes(static_cast<std::size_t>(m_innerThreads)) {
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
    const Candidate& best() {
        settleCollisions();
        return m_best;
    }
    const Candidate& bestCollisionFree() {
        settleCollisions();
        return m_bestFree;
    }
    // Phase 2: collisions count in the objective; the search goes on from the best so far.
    void countCollisions() {
        settleCollisions();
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
            const double mean = meanFold(x);
            const double tolerance = m_options.meanFoldTolerance * kDegrees;
            const double shift =
                std::clamp(mean, m_targetMean - tolerance, m_targetMean + tolerance) - mean;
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
        return detail::rulingPenalty(metrics, m_options.focalMargin);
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
        cost += rulingPenalty(measureRulings(m_shape));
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
            // Its mesh only when its collisions are checked now (deferred ones are rebuilt).
            BuildOptions build;
            build.rulingsOnly = !(m_options.avoidCollisions && !deferCollisions());
            try {
                m_verification->build(foldOf(y), build, m_verifiedShape);
                checked = &m_verifiedShape;
                cost += rulingPenalty(measureRulings(m_verifiedShape));
            } catch (const Error&) {
                cost += kUnbuildable;
            }
        }
        if (cost < objective(m_best) && m_options.candidatePenalty) {
            cost += m_options.candidatePenalty(foldOf(y), m_innerThreads);
        }
        if (cost >= objective(m_best)) {
            return cost;
        }
        Candidate candidate{cost, 0.0, true, y, pose.pose, pose.gapAfter, pose.maxGapAfter};
        if (m_options.avoidCollisions && deferCollisions()) {
            // Phase 1 compares costs without collisions, so a new best's collisions do not
            // steer the search: they are checked when the best is read (settleCollisions),
            // newest first, which finds the same best collision-free candidate with one or two
            // checks instead of one per improvement (half the generator's time was spent here).
            m_best = std::move(candidate);
            m_unsettled.push_back({m_best, checked == &m_verifiedShape});
            return m_best.cost;
        }
        if (m_options.avoidCollisions) {
            checkCollisions(*checked, candidate, m_innerThreads);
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

    // A Levenberg–Marquardt stage on the gap distances themselves (variable projection, Golub &
    // Pereyra 1973): the residuals are the K distances at the shape's optimal pose, so their
    // Jacobian in the shape variables is the finite-difference one at fixed pose with the pose
    // directions projected out, (I − J_p J_p⁺) J_y (Kaufman's approximation; J_p is the pose
    // Jacobian of the gap evaluator, exact for the current nearest points). Smoothness residuals
    // √w_s·Δ²y keep the profiles regular. A step that makes the rulings worse (invalid, or less
    // focal margin than required when the current shape had it) is refused like one that
    // raises the residual. It brings the simplex search near an optimum in a few dozen
    // builds per iteration instead of thousands of evaluations; the simplex then minimises the
    // true objective (mean gap and every penalty) from there. Returns y when nothing improved.
    std::vector<double> leastSquares(std::vector<double> y, int iterations) {
        PoseOptimizerOptions warmOptions = m_options.pose;
        warmOptions.tryAllStarts = false;  // a small step moves the optimum a little
        PoseOptimizer warm(warmOptions);
        const int torsionBegin = static_cast<int>(m_foldCount);
        const int count = static_cast<int>(y.size());
        const double torsionBound = m_options.torsionBound / kTorsionUnit;
        const double smoothWeight = std::sqrt(m_options.smoothnessWeight);
        y = held(y);
        struct State {
            double cost = std::numeric_limits<double>::infinity();
            double penalty = 0.0;
            SegmentPose pose;
            ReducedPose reduced;
            Eigen::VectorXd residual;
            std::vector<double> distances;  // the K gap distances at `reduced`
            Eigen::MatrixXd poseJacobian;   // K × 4, ∂distance/∂(a, b, tx, ty) there
        };
        GapEvaluator gap;
        GapEvaluator::Jacobian poseJacobian;
        // The residual of y at its optimal pose (warm-started from `from`); false when unbuildable.
        auto measure = [&](const std::vector<double>& at, const SegmentPose& from, State& state) {
            ++m_leastSquaresBuilds;
            try {
                m_builder.build(foldOf(at), {}, m_shape);
            } catch (const Error&) {
                return false;
            }
            state.penalty = rulingPenalty(measureRulings(m_shape));
            const PoseOptimization pose = warm.optimize(m_shape, m_builder.pattern(), from);
            if (m_options.candidatePenalty) {  // e.g. the frames towards the neighbouring keys
                state.penalty += m_options.candidatePenalty(foldOf(at), m_innerThreads);
            }
            state.pose = pose.pose;
            state.reduced = pose.reduced;
            gap.reset(m_shape, m_builder.pattern().segmentCount(), m_options.pose.gapSamples,
                      m_options.pose.definition);
            gap.evaluate(state.reduced, &poseJacobian);
            state.distances = gap.distances();
            state.poseJacobian = poseJacobian;
            const std::vector<double>& d = state.distances;
            const int samples = static_cast<int>(d.size());
            const int smoothRows =
                std::max(0, torsionBegin - 2) + std::max(0, count - torsionBegin - 2);
            state.residual.resize(samples + smoothRows);
            const double scale = 1.0 / std::sqrt(static_cast<double>(samples));
            for (int k = 0; k < samples; ++k) {
                state.residual[k] = scale * d[static_cast<std::size_t>(k)];
            }
            int row = samples;
            for (int begin : {0, torsionBegin}) {
                const int end = begin == 0 ? torsionBegin : count;
                for (int j = begin + 1; j + 1 < end; ++j) {
                    state.residual[row++] = smoothWeight * (at[j - 1] - 2.0 * at[j] + at[j + 1]);
                }
            }
            state.cost = state.residual.squaredNorm();
            return true;
        };
        State current;
        if (!measure(y, m_startPose, current)) {
            return y;
        }
        const std::vector<double> initial = y;
        const double initialCost = current.cost;
        double lambda = -1.0;
        Eigen::MatrixXd jacobian;
        bool fresh = false;  // the Jacobian belongs to the current y
        for (int iteration = 0; iteration < iterations; ++iteration) {
            if (m_cancel && m_cancel->load()) {
                break;
            }
            if (!fresh) {
                // The distances and pose directions at the current optimum, as measured.
                const std::vector<double>& base = current.distances;
                const int samples = static_cast<int>(base.size());
                const Eigen::MatrixXd& poseDirections = current.poseJacobian;
                jacobian.setZero(current.residual.size(), count);
                const double scale = 1.0 / std::sqrt(static_cast<double>(samples));
                for (int j = 0; j < count; ++j) {
                    constexpr double h = 1e-3;  // 0.001° of fold, 1e-6 /mm of torsion
                    std::vector<double> probe = y;
                    probe[static_cast<std::size_t>(j)] += h;
                    ++m_leastSquaresBuilds;
                    try {
                        m_builder.build(foldOf(probe), {}, m_shape);
                    } catch (const Error&) {
                        continue;  // a column of zeros: that direction is not taken
                    }
                    gap.reset(m_shape, m_builder.pattern().segmentCount(),
                              m_options.pose.gapSamples, m_options.pose.definition);
                    gap.evaluate(current.reduced, nullptr);
                    const std::vector<double>& d = gap.distances();
                    for (int k = 0; k < samples; ++k) {
                        jacobian(k, j) =
                            scale *
                            (d[static_cast<std::size_t>(k)] - base[static_cast<std::size_t>(k)]) /
                            h;
                    }
                }
                // Project out what the pose absorbs: J ← (I − P P⁺) J on the gap rows.
                const Eigen::MatrixXd gapRows = jacobian.topRows(samples);
                const Eigen::MatrixXd normal = poseDirections.transpose() * poseDirections +
                                               1e-12 * Eigen::MatrixXd::Identity(4, 4);
                jacobian.topRows(samples) =
                    gapRows -
                    poseDirections * normal.ldlt().solve(poseDirections.transpose() * gapRows);
                int row = samples;
                for (int begin : {0, torsionBegin}) {
                    const int end = begin == 0 ? torsionBegin : count;
                    for (int j = begin + 1; j + 1 < end; ++j, ++row) {
                        jacobian(row, j - 1) = smoothWeight;
                        jacobian(row, j) = -2.0 * smoothWeight;
                        jacobian(row, j + 1) = smoothWeight;
                    }
                }
                fresh = true;
            }
            const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
            const Eigen::VectorXd gradient = jacobian.transpose() * current.residual;
            if (lambda < 0.0) {
                lambda = 1e-3 * std::max(1e-12, normal.diagonal().maxCoeff());
            }
            Eigen::MatrixXd damped = normal;
            for (int j = 0; j < count; ++j) {
                damped(j, j) += lambda * std::max(normal(j, j), 1e-9);
            }
            Eigen::VectorXd step = damped.ldlt().solve(-gradient);
            if (m_options.holdMeanFoldAngle && m_options.meanFoldTolerance == 0.0) {
                step.head(torsionBegin).array() -= step.head(torsionBegin).mean();
            }
            std::vector<double> trial = y;
            for (int j = 0; j < count; ++j) {
                trial[static_cast<std::size_t>(j)] += step[j];
                if (j >= torsionBegin) {
                    trial[static_cast<std::size_t>(j)] =
                        std::clamp(trial[static_cast<std::size_t>(j)], -torsionBound, torsionBound);
                }
            }
            trial = held(trial);
            State next;
            const bool built = measure(trial, current.pose, next);
            const bool rulingsKept = built && (next.penalty <= current.penalty + 1e-12);
            if (built && rulingsKept && next.cost < current.cost) {
                const double decrease = (current.cost - next.cost) / std::max(current.cost, 1e-300);
                y = std::move(trial);
                current = std::move(next);
                fresh = false;
                lambda = std::max(lambda / 3.0, 1e-12);
                if (decrease < 1e-6 || step.norm() < 1e-6) {
                    break;
                }
            } else {
                lambda *= 4.0;
                if (lambda > 1e12) {
                    break;
                }
            }
        }
        return current.cost < initialCost ? y : initial;
    }

    int leastSquaresBuilds() const { return m_leastSquaresBuilds; }

private:
    // Collisions decide nothing in phase 1 when no target gap can stop the search early.
    bool deferCollisions() const { return !m_countCollisions && !(m_options.targetGap > 0.0); }

    void checkCollisions(const SegmentShape& shape, Candidate& candidate, int threads) const {
        const CollisionReport collisions =
            findCollisions(shape, candidate.pose, m_builder.pattern().segmentCount(),
                           m_options.collisions, threads);
        if (!collisions.empty()) {
            candidate.collisionFree = false;
            candidate.collisionPenalty = kCollision + kCollisionDepthWeight * collisions.maxDepth;
        }
    }

    // The deferred checks of phase 1's successive bests (their costs decrease): the newest is the
    // current best and gets its collision penalty; scanning back, the first free of collisions is
    // the lowest-cost free one, exactly the candidate checking every improvement would have kept.
    // The newest (always needed) is checked on all inner threads; the scan goes on checking as
    // many candidates at once as there are inner threads and reads their verdicts in the same
    // order, so a check beyond the first free one is only wasted work.
    void settleCollisions() {
        bool freeFound = false;
        bool newest = true;
        std::size_t remaining = m_unsettled.size();  // the unchecked ones: [0, remaining)
        while (remaining > 0 && !freeFound) {
            const int batch = newest ? 1
                                     : static_cast<int>(std::min(
                                           remaining, static_cast<std::size_t>(m_innerThreads)));
            const int threadsPerCheck = batch == 1 ? m_innerThreads : 1;
            parallelFor(batch, batch, nullptr, [&](int k, int worker) {
                Unsettled& unsettled = m_unsettled[remaining - 1 - static_cast<std::size_t>(k)];
                // Rebuilt at the sampling it was judged at (the verification one unless that
                // failed).
                const SegmentBuilder& builder = unsettled.verified ? *m_verification : m_builder;
                SegmentShape& shape = m_settlingShapes[static_cast<std::size_t>(worker)];
                builder.build(foldOf(unsettled.candidate.y), {}, shape);
                if (newest) {
                    checkCollisions(shape, unsettled.candidate, threadsPerCheck);
                } else if (collides(shape, unsettled.candidate.pose,
                                    m_builder.pattern().segmentCount(), m_options.collisions,
                                    threadsPerCheck)) {
                    // An older best counts only when free: whether it collides is enough (the
                    // check stops at the first colliding pair; its depth is not needed).
                    unsettled.candidate.collisionFree = false;
                    unsettled.candidate.collisionPenalty = kCollision;
                }
            });
            for (int k = 0; k < batch && !freeFound; ++k) {
                const Candidate& candidate =
                    m_unsettled[remaining - 1 - static_cast<std::size_t>(k)].candidate;
                if (newest) {
                    m_best = candidate;
                    newest = false;
                }
                if (candidate.collisionFree) {
                    freeFound = true;
                    if (candidate.cost < m_bestFree.cost) {
                        m_bestFree = candidate;
                    }
                }
            }
            remaining -= static_cast<std::size_t>(batch);
        }
        m_unsettled.clear();
    }

    struct Unsettled {
        Candidate candidate;
        bool verified = false;  // judged at the verification sampling
    };

    const SegmentBuilder& m_builder;
    const SegmentBuilder* m_verification;
    const ShapeOptimizerOptions& m_options;
    const std::atomic<bool>* m_cancel;
    std::size_t m_foldCount;
    SegmentPose m_startPose;
    PoseOptimizer m_poseOptimizer;
    Clock::time_point m_began;
    int m_innerThreads = 1;                      // free for work inside one evaluation
    std::vector<SegmentShape> m_settlingShapes;  // one per inner thread
    std::vector<double> m_x0;
    double m_targetMean = 0.0;
    SegmentShape m_shape, m_verifiedShape;
    Candidate m_best, m_bestFree;
    std::vector<Unsettled> m_unsettled;
    bool m_countCollisions = false;
    int m_evaluations = 0;
    int m_leastSquaresBuilds = 0;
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
    if (!(std::isfinite(meanFoldTolerance) && meanFoldTolerance >= 0.0 &&
          meanFoldTolerance < 0.5 * limit)) {
        throw InvalidInputError("the mean-fold tolerance must be between 0° and 90°");
    }
    if (globalSamples < 0 || globalSamples > 100000 || leastSquaresIterations < 0 ||
        localStarts < 1 || localStarts > 1000 || threads < 0) {
        throw InvalidInputError(
            "the global samples must be 0 or more, the local starts 1 or more and the threads 0 "
            "(one per core) or more");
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
    out << ", material gap " << materialGapRms << " mm rms (seam bound " << seam.rms
        << "; its boundary creases meet by a turn of " << seam.turn * kDegrees
        << "° (closed: " << symmetryTurn * kDegrees << "°) and a shift of " << seam.shift << " mm";
    if (closingMeanFold) {
        out << "; they would meet by " << symmetryTurn * kDegrees << "° at a mean fold of "
            << *closingMeanFold * kDegrees << "°, seam bound " << closingSeamBound << " mm there";
    }
    out << ")";
    if (!binding.empty()) {
        out << "; bound by";
        for (std::size_t k = 0; k < binding.size(); ++k) {
            out << (k == 0 ? " " : ", ") << binding[k];
        }
    }
    if (localSearches > 1 || globalSamples > 0) {
        out << "; " << globalSamples << " global samples, " << localSearches
            << " local searches, start " << winningStart << " won";
    }
    out << "; " << evaluations << " evaluations";
    if (leastSquaresBuilds > 0) {
        out << " and " << leastSquaresBuilds << " least-squares builds";
    }
    out << " in " << seconds << " s, " << toString(stopReason);
    return out.str();
}

namespace {

// One local search (two Subplex phases, see optimiseShape) from x; the start measured first.
struct LocalSearch {
    Candidate best;  // by total, the collision-free one preferred (see below)
    Candidate startBest;
    ShapeStopReason stop = ShapeStopReason::Converged;
    bool collisionsBound = false;  // phase 1's best collided: phase 2 had to avoid collisions
    int evaluations = 0;
    int leastSquaresBuilds = 0;
};

LocalSearch searchLocally(Problem& problem, const std::vector<double>& x0,
                          const ShapeOptimizerOptions& options, const std::atomic<bool>* cancel) {
    LocalSearch local;
    ShapeStopReason& stop = local.stop;
    bool search = true;
    try {
        problem.evaluate(x0);
    } catch (const nlopt::forced_stop&) {
        stop =
            problem.targetReached() ? ShapeStopReason::TargetReached : ShapeStopReason::Cancelled;
        search = false;
    }
    local.startBest = problem.best();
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
    if (search && local.startBest.maxGap > 0.0) {
        // (search may turn false on the way: a target reached or a cancel in the first stage)
        // Phase 1 ignores collisions: their penalty is a cliff the simplex does not cross, and
        // shapes on the far side of a colliding region are often free again (frame 100 of the
        // example: 0.62 → 0.55 mm with collisions in the objective, 0.051 mm collision-free
        // without). Phase 2 counts them, from phase 1's best, when that best still collides.
        const int phase1 =
            options.avoidCollisions ? options.maxEvaluations * 2 / 3 : options.maxEvaluations;
        std::vector<double> from = x0;
        if (options.leastSquaresIterations > 0) {
            const std::vector<double> y = problem.leastSquares(x0, options.leastSquaresIterations);
            if (y != x0) {
                try {
                    problem.evaluate(y);
                } catch (const nlopt::forced_stop&) {
                    stop = problem.targetReached() ? ShapeStopReason::TargetReached
                                                   : ShapeStopReason::Cancelled;
                    search = false;
                }
                if (std::isfinite(problem.best().cost)) {
                    from = problem.best().y;
                }
            }
        }
        const bool completed = search && runPhase(from, phase1);
        if (completed && options.avoidCollisions && !problem.best().collisionFree) {
            local.collisionsBound = true;
            const std::vector<double> phase2From = problem.best().y;
            problem.countCollisions();
            runPhase(phase2From, options.maxEvaluations - problem.evaluations());
        }
    }
    // The best free of collisions unless a colliding one is better in total (it then carries
    // the other penalties' cost too, e.g. nothing free had valid rulings).
    const Candidate& phaseBest = problem.best();
    const Candidate& free = problem.bestCollisionFree();
    local.best =
        std::isfinite(free.cost) && free.total() <= phaseBest.total() + 1e-12 ? free : phaseBest;
    local.evaluations = problem.evaluations();
    local.leastSquaresBuilds = problem.leastSquaresBuilds();
    return local;
}

// The global phase's start shapes around x0 (scaled variables: ρ in degrees, τ in 1e-3/mm):
// constant torsion levels of both signs, torsion and fold slopes along the crease and, within
// the mean-fold tolerance, fold levels, on Roberts' R4 low-discrepancy sequence. Torsion is
// scaled by the crease length L: a level c turns the crease's frame by c radians over its
// length (the bundled dome: τL ≈ 0.67, the closed state −0.2 … −0.04).
std::vector<std::vector<double>> globalSamples(const std::vector<double>& x0, std::size_t foldCount,
                                               double creaseLength,
                                               const ShapeOptimizerOptions& options) {
    // g: the root of x⁵ = x + 1; α_i = g^−(i+1).
    double g = 1.2;
    for (int i = 0; i < 60; ++i) {
        g = std::pow(1.0 + g, 0.2);
    }
    const double alpha[4] = {1.0 / g, 1.0 / (g * g), 1.0 / (g * g * g), 1.0 / (g * g * g * g)};
    const std::size_t torsionCount = x0.size() - foldCount;
    const double perLength = 1.0 / (creaseLength * kTorsionUnit);  // 1/L in torsion units
    const double bound = options.torsionBound / kTorsionUnit;
    std::vector<std::vector<double>> samples;
    for (int k = 0; k < options.globalSamples; ++k) {
        double u[4];
        for (int i = 0; i < 4; ++i) {
            const double x = 0.5 + (k + 1) * alpha[i];
            u[i] = 2.0 * (x - std::floor(x)) - 1.0;  // in [−1, 1)
        }
        const double torsionLevel = 1.2 * u[0] * perLength;
        const double torsionSlope = 0.8 * u[1] * perLength;
        const double foldSlope = 12.0 * u[2];  // [deg] from the first to the last control point
        const double foldLevel = options.meanFoldTolerance * kDegrees * u[3];
        std::vector<double> y = x0;
        auto along = [](std::size_t j, std::size_t count) {
            return count > 1 ? static_cast<double>(j) / static_cast<double>(count - 1) - 0.5 : 0.0;
        };
        for (std::size_t j = 0; j < foldCount; ++j) {
            y[j] += foldLevel + foldSlope * along(j, foldCount);
        }
        for (std::size_t j = 0; j < torsionCount; ++j) {
            y[foldCount + j] =
                std::clamp(y[foldCount + j] + torsionLevel + torsionSlope * along(j, torsionCount),
                           -bound, bound);
        }
        samples.push_back(std::move(y));
    }
    return samples;
}

// Where the seam's turn would be right (ShapeOptimization::closingMeanFold): the result's fold
// profile moved by a constant δ, scanned from δ = 0 outwards in 2° steps for the first change of
// sign of turn(δ) − 2π/N within the fold bounds, then bisected. A hint for the designer (fold
// more or less), not a closable state: the seam bound there says how near congruence it is.
void findClosingLevel(const SegmentBuilder& builder, const ShapeOptimizerOptions& options,
                      ShapeOptimization& result) {
    const int samples = options.pose.gapSamples;
    SegmentShape shape;
    auto turnError = [&](double offset, double* seamRms) -> std::optional<double> {
        FoldParameters moved = result.fold;
        for (double& rho : moved.foldAngle) {
            rho += offset;
            if (rho < options.foldAngleMin || rho > options.foldAngleMax) {
                return std::nullopt;
            }
        }
        try {
            builder.build(moved, {}, shape);
        } catch (const Error&) {
            return std::nullopt;
        }
        const SeamFit fit = fitSeam(shape, samples);
        if (seamRms) {
            *seamRms = fit.rms;
        }
        return fit.turn - result.symmetryTurn;
    };
    constexpr double kStep = 2.0 / kDegrees;
    constexpr int kSteps = 90;  // up to ±180°: the fold bounds end the scan first
    for (int k = 1; k <= kSteps; ++k) {
        for (const double direction : {-1.0, 1.0}) {  // at equal distance, less folded first
            const double inner = direction * (k - 1) * kStep, outer = direction * k * kStep;
            const std::optional<double> a = turnError(inner, nullptr);
            const std::optional<double> b = turnError(outer, nullptr);
            if (!a || !b || (*a > 0.0) == (*b > 0.0)) {
                continue;
            }
            double low = inner, high = outer, lowError = *a;
            for (int iteration = 0; iteration < 30; ++iteration) {
                const double middle = 0.5 * (low + high);
                const std::optional<double> m = turnError(middle, nullptr);
                if (!m) {
                    break;
                }
                if ((*m > 0.0) == (lowError > 0.0)) {
                    low = middle;
                    lowError = *m;
                } else {
                    high = middle;
                }
            }
            const double offset = 0.5 * (low + high);
            double rms = 0.0;
            if (turnError(offset, &rms)) {
                result.closingMeanFold = result.meanFoldAfter + offset;
                result.closingSeamBound = rms;
            }
            return;
        }
    }
}

}  // namespace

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
    const int threads = threadCount(options.threads);
    // Every search reports into one count; the caller's callback sees one thread at a time.
    ShapeOptimizerOptions searchOptions = options;
    std::atomic<int> evaluationsSoFar{0};
    std::mutex progressMutex;
    const int planned =
        options.globalSamples + options.maxEvaluations * std::max(1, options.localStarts);
    if (options.progress) {
        searchOptions.progress = [&](int, int) {
            const int done = ++evaluationsSoFar;
            const std::lock_guard lock(progressMutex);
            options.progress(std::min(done, planned), planned);
        };
    }
    Problem reference(builder, verification, start, startPose, searchOptions, cancel);
    const std::vector<double>& x0 = reference.start();

    // The global phase: every sample measured in full by a problem of its own (no earlier best
    // to skip against), ranked with the start by total cost; ties keep the earlier sample.
    std::vector<std::vector<double>> starts{x0};
    if (options.globalSamples > 0) {
        std::vector<std::vector<double>> samples =
            globalSamples(x0, reference.foldCount(), builder.pattern().creaseLength(), options);
        samples.insert(samples.begin(), x0);
        std::vector<double> cost(samples.size(), std::numeric_limits<double>::infinity());
        parallelFor(static_cast<int>(samples.size()), threads, cancel, [&](int k, int) {
            Problem single(builder, verification, start, startPose, searchOptions, cancel);
            try {
                single.evaluate(samples[static_cast<std::size_t>(k)]);
            } catch (const nlopt::forced_stop&) {
                if (!single.targetReached()) {
                    return;  // cancelled
                }
            }
            cost[static_cast<std::size_t>(k)] = single.best().total();
        });
        std::vector<std::size_t> order(samples.size());
        for (std::size_t k = 0; k < order.size(); ++k) {
            order[k] = k;
        }
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return cost[a] < cost[b]; });
        starts.clear();
        for (std::size_t k : order) {
            if (static_cast<int>(starts.size()) < options.localStarts) {
                starts.push_back(samples[k]);
            }
        }
        result.globalSamples = options.globalSamples;
    }

    // The local searches, each with its own problem; the best total wins, ties to the earlier.
    // The threads beyond one per search work inside the searches.
    std::vector<LocalSearch> locals(starts.size());
    const int innerThreads = std::max(1, threads / static_cast<int>(starts.size()));
    parallelFor(static_cast<int>(starts.size()), threads, cancel, [&](int k, int) {
        Problem problem(builder, verification, start, startPose, searchOptions, cancel,
                        innerThreads);
        locals[static_cast<std::size_t>(k)] =
            searchLocally(problem, starts[static_cast<std::size_t>(k)], searchOptions, cancel);
    });
    // The start's own cost, measured like every candidate: the reference the result must beat
    // (a local search from the start measured it first; otherwise it is measured here).
    const auto fromStart = std::find(starts.begin(), starts.end(), x0);
    if (fromStart == starts.end()) {
        try {
            reference.evaluate(x0);
        } catch (const nlopt::forced_stop&) {
        }
    }
    const Candidate startBest =
        fromStart == starts.end()
            ? reference.best()
            : locals[static_cast<std::size_t>(fromStart - starts.begin())].startBest;
    const double startCost = startBest.total();
    result.gapBefore = startBest.gap;
    result.maxGapBefore = startBest.maxGap;
    std::size_t winner = 0;
    int evaluations = reference.evaluations();
    for (std::size_t k = 0; k < locals.size(); ++k) {
        evaluations += locals[k].evaluations;
        result.leastSquaresBuilds += locals[k].leastSquaresBuilds;
        if (locals[k].best.total() < locals[winner].best.total()) {
            winner = k;
        }
    }
    const LocalSearch& won = locals[winner];
    ShapeStopReason stop = won.stop;
    for (const LocalSearch& local : locals) {
        if (local.stop == ShapeStopReason::Cancelled) {
            stop = ShapeStopReason::Cancelled;
        }
    }
    if (cancel && cancel->load()) {
        stop = ShapeStopReason::Cancelled;
    }
    result.localSearches = static_cast<int>(starts.size());
    result.winningStart = static_cast<int>(winner);
    if (stop == ShapeStopReason::Cancelled && !std::isfinite(won.best.cost) &&
        !std::isfinite(startBest.cost)) {
        result.fold = start;
        result.pose = startPose;
        result.evaluations = evaluations + options.globalSamples;
        result.stopReason = stop;
        return result;
    }
    const Candidate& best = won.best;
    const bool improved = std::isfinite(best.total()) && best.total() < startCost - 1e-12;
    if (!improved && stop != ShapeStopReason::Cancelled && stop != ShapeStopReason::TargetReached) {
        stop = ShapeStopReason::NoImprovement;
    }
    // The result, measured once more in full (the start itself when nothing beat it).
    const Candidate& chosen = improved ? best : startBest;
    const std::vector<double>& chosenY = chosen.y.empty() ? x0 : chosen.y;  // start unbuildable
    result.fold = improved ? reference.foldOf(best.y) : start;
    result.pose = chosen.pose;
    result.gapAfter = chosen.gap;
    result.maxGapAfter = chosen.maxGap;
    result.meanFoldBefore = reference.meanFold(x0) / kDegrees;
    result.meanFoldAfter = reference.meanFold(chosenY) / kDegrees;
    result.foldWithinBounds = reference.boundViolation(chosenY) == 0.0;
    const SegmentShape shape = (verification ? *verification : builder).build(result.fold);
    const SegmentMetrics metrics = measureRulings(shape);
    result.rulingCrossings = metrics.rulingCrossingCount();
    result.rulingsValid = metrics.valid();
    result.focalMargin = metrics.focal.margin;
    if (options.avoidCollisions) {
        const CollisionReport collisions = findCollisions(
            shape, result.pose, builder.pattern().segmentCount(), options.collisions, threads);
        result.collisionDepth = collisions.empty() ? 0.0 : collisions.maxDepth;
    }
    // What the result sits on: an exact penalty's optimum lies on its constraint's boundary.
    if (!result.rulingsValid || result.rulingCrossings > 0 ||
        result.focalMargin < 1.25 * options.focalMargin) {
        result.binding.emplace_back("rulings");
    }
    if (improved && won.collisionsBound) {
        result.binding.emplace_back("collisions");
    }
    // The seam: how far any pose could bring the boundary creases together, against the pose
    // found. A material gap near the bound leaves nothing to the pose: the shape must change.
    const int segments = builder.pattern().segmentCount();
    result.materialGapRms =
        measureGap(shape, result.pose, segments, options.pose.gapSamples, GapDefinition::Material)
            .rms;
    result.seam = fitSeam(shape, options.pose.gapSamples);
    constexpr double kSeamBinds = 1.25;  // the material gap within 25 % of its bound
    constexpr double kSeamNoise = 0.01;  // [mm] below this a bound says nothing
    if (result.seam.rms > kSeamNoise && result.materialGapRms <= kSeamBinds * result.seam.rms) {
        result.binding.emplace_back("the seam");
    }
    result.symmetryTurn = 2.0 * std::numbers::pi / segments;
    constexpr double kTurnBinds = 1.0;  // [°] a seam that closes meets by 2π/N to well within
    if (std::abs(result.seam.turn - result.symmetryTurn) * kDegrees > kTurnBinds) {
        result.binding.emplace_back("the seam's turn");
        findClosingLevel(builder, options, result);
    }
    const double lo = options.foldAngleMin * kDegrees, hi = options.foldAngleMax * kDegrees;
    for (std::size_t j = 0; j < reference.foldCount(); ++j) {
        if (chosenY[j] < lo + 0.5 || chosenY[j] > hi - 0.5) {
            result.binding.emplace_back("fold bounds");
            break;
        }
    }
    if (options.holdMeanFoldAngle &&
        std::abs(std::abs(result.meanFoldAfter - result.meanFoldBefore) -
                 options.meanFoldTolerance) < 1e-3 / kDegrees) {
        result.binding.emplace_back("mean fold");
    }
    result.evaluations = evaluations + (result.globalSamples > 0 ? options.globalSamples : 0);
    result.seconds = std::chrono::duration<double>(Clock::now() - began).count();
    result.stopReason = stop;
    return result;
}

}  // namespace rotafold
