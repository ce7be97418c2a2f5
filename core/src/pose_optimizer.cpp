#include "rotafold/pose_optimizer.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <vector>

#include "rotafold/error.h"

namespace rotafold {

namespace {

using Clock = std::chrono::steady_clock;

double secondsNow() {
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// Largest distance of the points from the line through the first and last point.
double deviationFromChord(const std::vector<Eigen::Vector3d>& points) {
    const Eigen::Vector3d a = points.front();
    const Eigen::Vector3d chord = points.back() - a;
    const double length = chord.norm();
    double deviation = 0.0;
    for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector3d v = p - a;
        deviation = std::max(deviation, length > 0.0 ? v.cross(chord).norm() / length : v.norm());
    }
    return deviation;
}

}  // namespace

void PoseOptimizerOptions::validate() const {
    if (gapSamples < 2 || gapSamples > 100000) {
        throw InvalidInputError("pose optimiser: gap samples must be between 2 and 100000 (got " +
                                std::to_string(gapSamples) + ")");
    }
    if (maxIterations < 1) {
        throw InvalidInputError("pose optimiser: the iteration limit must be at least 1");
    }
    if (!(maxSeconds > 0.0) || !std::isfinite(maxSeconds)) {
        throw InvalidInputError("pose optimiser: the time limit must be a positive number");
    }
    if (!(stepTolerance >= 0.0) || !(gapTolerance >= 0.0) || !std::isfinite(stepTolerance) ||
        !std::isfinite(gapTolerance)) {
        throw InvalidInputError("pose optimiser: tolerances must be finite and not negative");
    }
    if (!(screwAngleGate >= 0.0) || !std::isfinite(screwAngleGate)) {
        throw InvalidInputError("pose optimiser: the screw-axis gate must be a finite angle >= 0");
    }
}

std::string toString(PoseStopReason reason) {
    switch (reason) {
        case PoseStopReason::Converged:
            return "converged";
        case PoseStopReason::IterationLimit:
            return "iteration limit";
        case PoseStopReason::TimeLimit:
            return "time limit";
        case PoseStopReason::NoImprovement:
            return "no improvement on the given pose";
        case PoseStopReason::AlreadyClosed:
            return "gap already zero";
    }
    return "unknown";
}

std::string toString(PoseStart start) {
    switch (start) {
        case PoseStart::Given:
            return "given pose";
        case PoseStart::Identity:
            return "identity";
        case PoseStart::ScrewAxis:
            return "screw axis";
    }
    return "unknown";
}

namespace {

// The pose P that carries the screw axis of M(x) = rotation·x + translation onto the z axis, so
// that P⁻¹·Rz(2π/N)·P = M (the neighbour's B− onto our B+); none when M's turn is not within the
// gate of 2π/N.
std::optional<SegmentPose> poseOfScrew(const Eigen::Matrix3d& rotation,
                                       const Eigen::Vector3d& translation, double wanted,
                                       double angleGate) {
    const Eigen::AngleAxisd angleAxis(rotation);
    if (angleAxis.angle() < 1e-6 || std::abs(angleAxis.angle() - wanted) > angleGate) {
        return std::nullopt;
    }
    const Eigen::Vector3d axis = angleAxis.axis();
    const Eigen::Vector3d along = translation - translation.dot(axis) * axis;
    const Eigen::Vector3d centre =
        (Eigen::Matrix3d::Identity() - rotation).completeOrthogonalDecomposition().solve(along);
    SegmentPose pose;
    pose.rotation = Eigen::Quaterniond::FromTwoVectors(axis, Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d posedCentre = pose.rotation * centre;
    pose.translation = Eigen::Vector3d(-posedCentre.x(), -posedCentre.y(), 0.0);
    return pose;
}

}  // namespace

std::optional<SegmentPose> screwAxisGuess(const GapEvaluator& samples, double angleGate) {
    const std::vector<Eigen::Vector3d>& target = samples.leftSamples();   // B+(u_k)
    const std::vector<Eigen::Vector3d>& source = samples.rightSamples();  // B−(u_k)
    if (target.size() < 3) {
        return std::nullopt;
    }
    const double wanted = 2.0 * std::numbers::pi / samples.segmentCount();
    const double scale = std::max((target.back() - target.front()).norm(), 1.0);
    if (deviationFromChord(target) < 1e-9 * scale && deviationFromChord(source) < 1e-9 * scale) {
        // Both boundary creases straight (the flat state, or creases on which no ruling ends):
        // every turn about their line fits them, so Kabsch's axis is arbitrary (§5.5); of those
        // fits, the one nearest a closed seam's screw (gap.h, fitSeam).
        Eigen::Matrix3Xd left(3, static_cast<Eigen::Index>(target.size()));
        Eigen::Matrix3Xd right(3, static_cast<Eigen::Index>(source.size()));
        for (std::size_t k = 0; k < target.size(); ++k) {
            left.col(static_cast<Eigen::Index>(k)) = target[k];
            right.col(static_cast<Eigen::Index>(k)) = source[k];
        }
        const SeamFit fit = fitSeam(left, right, wanted);
        return poseOfScrew(fit.rotation, fit.translation, wanted, angleGate);
    }
    // Kabsch: the rigid motion M with M(B−(u)) ≈ B+(u).
    Eigen::Vector3d sourceMean = Eigen::Vector3d::Zero(), targetMean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < source.size(); ++k) {
        sourceMean += source[k];
        targetMean += target[k];
    }
    sourceMean /= static_cast<double>(source.size());
    targetMean /= static_cast<double>(target.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < source.size(); ++k) {
        covariance += (target[k] - targetMean) * (source[k] - sourceMean).transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();
    correction(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    const Eigen::Matrix3d rotation = svd.matrixU() * correction * svd.matrixV().transpose();
    const Eigen::Vector3d translation = targetMean - rotation * sourceMean;
    return poseOfScrew(rotation, translation, wanted, angleGate);
}

struct PoseOptimizer::Run {
    Eigen::Vector4d reduced = Eigen::Vector4d::Zero();          // (a, b, tx, ty)
    Eigen::Vector4d leastSquaresEnd = Eigen::Vector4d::Zero();  // where Levenberg–Marquardt ended
    double initialMean = 0.0;
    double mean = std::numeric_limits<double>::infinity();
    int iterations = 0;
    PoseStopReason stopReason = PoseStopReason::Converged;
};

PoseOptimizer::PoseOptimizer(PoseOptimizerOptions options) {
    setOptions(options);
}

void PoseOptimizer::setOptions(const PoseOptimizerOptions& options) {
    options.validate();
    m_options = options;
}

// The reduced pose of the parameters: (a, b) and, when the apex is held on the axis, the
// translation that puts it there.
static Eigen::Vector4d fullParameters(const Eigen::VectorXd& x, bool apexOnAxis,
                                      const Eigen::Vector3d& apex) {
    if (!apexOnAxis) {
        return Eigen::Vector4d(x[0], x[1], x[2], x[3]);
    }
    const Eigen::Vector3d posedApex = tiltOf(x[0], x[1]).rotation * apex;
    return Eigen::Vector4d(x[0], x[1], -posedApex.x(), -posedApex.y());
}

namespace {
// A least-squares iterate closer than this fraction of the boundary crease length (angles
// measured by the arc they sweep at that length) to where an earlier start's least-squares stage
// ended is in that start's basin. Different branches (open, closed) are tens of degrees apart;
// the least-squares stage stops within a small fraction of a millimetre of its minimum.
constexpr double kSameBasin = 0.02;

double basinDistance(const Eigen::Vector4d& p, const Eigen::Vector4d& q, double lengthScale) {
    const Eigen::Vector4d d = p - q;
    return std::sqrt(lengthScale * lengthScale * (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2] +
                     d[3] * d[3]);
}
}  // namespace

PoseOptimizer::Run PoseOptimizer::runFrom(const ReducedPose& start, double deadline,
                                          const std::vector<Run>& earlier) {
    const bool apexOnAxis = m_options.constraint == PoseConstraint::ApexOnAxis;
    const int dims = apexOnAxis ? 2 : 4;
    const int samples = m_evaluator.sampleCount();

    // Residuals r = distances and their Jacobian in the free parameters.
    Eigen::MatrixXd& jacobian = m_buffers.jacobian;
    Eigen::VectorXd& residual = m_buffers.residual;
    jacobian.resize(samples, dims);
    residual.resize(samples);
    // The Jacobian at x, of the evaluator's last evaluation (which must have been of x).
    auto jacobianAt = [&](const Eigen::VectorXd& x, Eigen::MatrixXd& j) {
        const Eigen::Vector4d full = fullParameters(x, apexOnAxis, m_apex);
        m_evaluator.jacobianOfLast(ReducedPose{full[0], full[1], full[2], full[3]}, &m_jacobian);
        if (!apexOnAxis) {
            j = m_jacobian;
            return;
        }
        // Chain rule through t_xy = −(A(a, b) X_0)_xy.
        const Tilt tilt = tiltOf(x[0], x[1]);
        const Eigen::Vector3d dtA = -(tilt.byA * m_apex), dtB = -(tilt.byB * m_apex);
        j.col(0) = m_jacobian.col(0) + m_jacobian.col(2) * dtA.x() + m_jacobian.col(3) * dtA.y();
        j.col(1) = m_jacobian.col(1) + m_jacobian.col(2) * dtB.x() + m_jacobian.col(3) * dtB.y();
    };
    // The residuals at x, and their Jacobian unless `j` is null.
    auto evaluateResiduals = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd* j) {
        const Eigen::Vector4d full = fullParameters(x, apexOnAxis, m_apex);
        const double mean =
            m_evaluator.evaluate(ReducedPose{full[0], full[1], full[2], full[3]}, nullptr);
        ++m_evaluations;
        r = Eigen::Map<const Eigen::VectorXd>(m_evaluator.distances().data(), samples);
        if (j) {
            jacobianAt(x, *j);
        }
        return mean;
    };
    auto evaluate = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::MatrixXd& j) {
        return evaluateResiduals(x, r, &j);
    };

    Run run;
    Eigen::VectorXd x(dims);
    x[0] = start.a;
    x[1] = start.b;
    if (!apexOnAxis) {
        x[2] = start.tx;
        x[3] = start.ty;
    }
    run.initialMean = evaluate(x, residual, jacobian);
    double cost = residual.squaredNorm();
    Eigen::VectorXd bestX = x;
    double bestMean = run.initialMean;

    // Levenberg–Marquardt with Marquardt's diagonal scaling (radians and millimetres mix). It
    // finds the basin; its linear convergence on this large-residual problem is not worth
    // following to the end when the polish minimises the mean anyway.
    const double leastSquaresTolerance =
        m_options.polishMean ? std::max(m_options.gapTolerance, 1e-3) : m_options.gapTolerance;
    Eigen::VectorXd& trialResidual = m_buffers.trialResidual;
    trialResidual.resize(samples);
    // A start whose least-squares iterate reaches the basin of an earlier start would end at
    // the same optimum: it stops there and is not polished. The starts of an interpolated frame
    // nearly always share the basin: following each to its end took 2.8 times the gap
    // evaluations of the given start alone over the bundled motion, stopping there 1.6 times.
    auto inEarlierBasin = [&](const Eigen::VectorXd& point) {
        const Eigen::Vector4d full = fullParameters(point, apexOnAxis, m_apex);
        return std::any_of(earlier.begin(), earlier.end(), [&](const Run& other) {
            return basinDistance(other.leastSquaresEnd, full, m_lengthScale) <
                   kSameBasin * m_lengthScale;
        });
    };
    bool sharedBasin = false;
    double lambda = -1.0;
    bool converged = false;
    run.stopReason = PoseStopReason::IterationLimit;
    for (int iteration = 0; iteration < m_options.maxIterations; ++iteration) {
        if (secondsNow() > deadline) {
            run.stopReason = PoseStopReason::TimeLimit;
            break;
        }
        ++run.iterations;
        const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
        const Eigen::VectorXd gradient = jacobian.transpose() * residual;
        const Eigen::VectorXd diagonal = normal.diagonal().cwiseMax(1e-12);
        if (lambda < 0.0) {
            lambda = 1e-3;
        }
        bool accepted = false;
        while (!accepted) {
            Eigen::MatrixXd damped = normal;
            damped.diagonal() += lambda * diagonal;
            const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
            if (!step.allFinite()) {
                converged = true;
                break;
            }
            const Eigen::VectorXd trial = x + step;
            // The Jacobian only for an accepted trial (over the bundled motion half of them are
            // refused), from the evaluation just made: the values computed with every trial.
            const double trialMean = evaluateResiduals(trial, trialResidual, nullptr);
            const double trialCost = trialResidual.squaredNorm();
            if (trialCost < cost) {
                const double decrease = (cost - trialCost) / std::max(cost, 1e-300);
                x = trial;
                residual = trialResidual;
                jacobianAt(x, jacobian);
                cost = trialCost;
                if (trialMean < bestMean) {
                    bestMean = trialMean;
                    bestX = x;
                }
                lambda = std::max(lambda / 3.0, 1e-12);
                accepted = true;
                sharedBasin = inEarlierBasin(x);
                if (sharedBasin) {
                    converged = true;
                }
                if (step.norm() <= m_options.stepTolerance * (x.norm() + m_options.stepTolerance) ||
                    decrease <= leastSquaresTolerance) {
                    converged = true;
                }
            } else {
                lambda *= 4.0;
                if (lambda > 1e12 ||
                    step.norm() <= m_options.stepTolerance * (x.norm() + m_options.stepTolerance)) {
                    converged = true;  // no descent left at this resolution
                    break;
                }
            }
        }
        if (converged) {
            run.stopReason = PoseStopReason::Converged;
            break;
        }
    }

    run.leastSquaresEnd = fullParameters(x, apexOnAxis, m_apex);
    // Polish the mean itself (the paper's metric; least squares weights the large gaps more).
    if (m_options.polishMean && run.stopReason != PoseStopReason::TimeLimit && !sharedBasin) {
        struct PolishData {
            decltype(evaluate)* evaluateAt;
            Eigen::VectorXd* residual;
            Eigen::MatrixXd* jacobian;
            Eigen::VectorXd* bestX;
            double* bestMean;
            Eigen::VectorXd scale;
            int evaluations = 0;
        } data{&evaluate, &residual, &jacobian, &bestX, &bestMean, Eigen::VectorXd::Ones(dims)};
        // L-BFGS is not scale invariant: measure the angles by the arc they sweep at the size of
        // the segment, so that all parameters move points by comparable millimetres.
        data.scale.head(2).setConstant(m_lengthScale);
        auto function = [](unsigned n, const double* values, double* grad, void* opaque) {
            auto* d = static_cast<PolishData*>(opaque);
            const Eigen::VectorXd point =
                Eigen::Map<const Eigen::VectorXd>(values, n).cwiseQuotient(d->scale);
            const double mean = (*d->evaluateAt)(point, *d->residual, *d->jacobian);
            ++d->evaluations;
            if (grad) {
                Eigen::Map<Eigen::VectorXd>(grad, n) =
                    d->jacobian->colwise().mean().transpose().cwiseQuotient(d->scale);
            }
            if (mean < *d->bestMean) {
                *d->bestMean = mean;
                *d->bestX = point;
            }
            return mean;
        };
        nlopt::opt polish(nlopt::LD_LBFGS, static_cast<unsigned>(dims));
        polish.set_min_objective(function, &data);
        polish.set_xtol_abs(m_options.stepTolerance);
        polish.set_ftol_rel(m_options.gapTolerance);
        polish.set_maxeval(m_options.maxIterations);
        polish.set_maxtime(std::max(deadline - secondsNow(), 1e-4));
        const Eigen::VectorXd scaledStart = bestX.cwiseProduct(data.scale);
        std::vector<double> point(scaledStart.data(), scaledStart.data() + dims);
        double value = 0.0;
        nlopt::result result = nlopt::FAILURE;
        try {
            result = polish.optimize(point, value);
        } catch (const nlopt::roundoff_limited&) {
            result = nlopt::ROUNDOFF_LIMITED;  // the best point seen is kept
        } catch (const std::runtime_error&) {
            result = nlopt::FAILURE;  // nlopt's generic failure: the best point seen is kept
        }
        run.iterations += data.evaluations;
        if (result == nlopt::MAXTIME_REACHED) {
            run.stopReason = PoseStopReason::TimeLimit;
        } else if (result == nlopt::MAXEVAL_REACHED) {
            run.stopReason = PoseStopReason::IterationLimit;
        }
    }
    run.mean = bestMean;
    run.reduced = fullParameters(bestX, apexOnAxis, m_apex);
    return run;
}

PoseOptimization PoseOptimizer::optimize(const SegmentShape& shape, const CreasePattern& pattern,
                                         const SegmentPose& start) {
    const double deadline = secondsNow() + m_options.maxSeconds;
    m_evaluator.reset(shape, pattern.segmentCount(), m_options.gapSamples, m_options.definition);
    m_apex = shape.vertices3d.empty() ? Eigen::Vector3d::Zero() : shape.vertices3d.front();
    m_lengthScale = std::max(shape.leftBoundary.arcLength.back(), 1.0);
    m_evaluations = 0;

    PoseOptimization result;
    result.gapBefore = m_evaluator.evaluate(start);
    ++m_evaluations;
    auto finish = [&](const SegmentPose& pose) {
        result.pose = fixGauge(pose, shape, pattern);
        result.reduced = reducedFromPose(result.pose);
        result.gapAfter = m_evaluator.evaluate(result.pose);
        result.maxGapAfter = m_evaluator.metrics().max;
        const Eigen::Vector3d apex = result.pose.apply(m_apex);
        result.apexAxisDistance = std::hypot(apex.x(), apex.y());
        result.evaluations = m_evaluations + 1;
        return result;
    };
    if (!std::isfinite(result.gapBefore)) {
        throw InvalidInputError("the pose to optimise from is not finite");
    }
    if (result.gapBefore <= 1e-12 && m_options.constraint == PoseConstraint::Free) {
        result.stopReason = PoseStopReason::AlreadyClosed;
        return finish(start);
    }

    struct Candidate {
        PoseStart label;
        ReducedPose reduced;
        double gap = 0.0;  // mean gap at the start
    };
    std::vector<Candidate> candidates{{PoseStart::Given, reducedFromPose(start)}};
    if (m_options.tryAllStarts) {
        const ReducedPose& given = candidates.front().reduced;
        if (std::abs(given.a) + std::abs(given.b) > 1e-9 ||
            std::abs(given.tx) + std::abs(given.ty) > 1e-6) {
            candidates.push_back({PoseStart::Identity, ReducedPose{}});
        }
        if (const auto guess = screwAxisGuess(m_evaluator, m_options.screwAngleGate)) {
            candidates.push_back({PoseStart::ScrewAxis, reducedFromPose(*guess)});
        }
    }
    // The most promising start first (§5.5: "take the initial guess with the smallest gap"), and
    // each start a fair share of the time left, so that a slow machine or a long first run
    // cannot starve the other branch.
    for (Candidate& candidate : candidates) {
        candidate.gap = m_evaluator.evaluate(poseFromReduced(candidate.reduced));
        ++m_evaluations;
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.gap < b.gap; });
    std::optional<Run> best;
    std::vector<Run> runs;
    PoseStart bestStart = PoseStart::Given;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
        const double now = secondsNow();
        if (now > deadline && best) {
            break;
        }
        const double share = (deadline - now) / static_cast<double>(candidates.size() - k);
        const Run run = runFrom(candidates[k].reduced, now + std::max(share, 0.0), runs);
        runs.push_back(run);
        result.iterations += run.iterations;
        if (!best || run.mean < best->mean) {
            best = run;
            bestStart = candidates[k].label;
        }
    }
    // A run never ends above where it started, so with the apex held on the axis the result is
    // never worse than the given pose projected onto that constraint. Free: compare directly.
    if (m_options.constraint == PoseConstraint::Free && best->mean >= result.gapBefore) {
        result.stopReason = best->stopReason == PoseStopReason::TimeLimit
                                ? PoseStopReason::TimeLimit
                                : PoseStopReason::NoImprovement;
        return finish(start);
    }
    result.start = bestStart;
    result.stopReason = best->stopReason;
    const Eigen::Vector4d& r = best->reduced;
    return finish(poseFromReduced(ReducedPose{r[0], r[1], r[2], r[3]}));
}

}  // namespace rotafold
