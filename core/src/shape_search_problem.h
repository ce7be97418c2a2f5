#pragma once
// The shape search's problem (internal to shape_optimizer.cpp; MATH.md §10, shape optimisation):
// a candidate's fold angle and torsion built, posed, measured and penalised — the gap, the
// regulariser, the exact penalties of invalid rulings, bounds and collisions — with the
// least-squares and simplex stages' bookkeeping of the best candidates found.

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include "rotafold/collision.h"
#include "rotafold/error.h"
#include "rotafold/metrics.h"
#include "rotafold/parallel.h"
#include "rotafold/shape_optimizer.h"
#include "shape_penalties.h"

namespace rotafold::shape_search {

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
        m_targetMean = options.meanFoldCentre ? *options.meanFoldCentre * kDegrees : meanFold(m_x0);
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

}  // namespace rotafold::shape_search
