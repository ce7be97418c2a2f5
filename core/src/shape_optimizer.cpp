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
#include "shape_search_problem.h"

namespace rotafold {

namespace {

using detail::kDegrees;
using detail::kTorsionUnit;
using shape_search::Candidate;
using shape_search::Clock;
using shape_search::Problem;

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
          meanFoldTolerance < 0.5 * limit) ||
        (meanFoldCentre && !std::isfinite(*meanFoldCentre))) {
        throw InvalidInputError(
            "the mean-fold tolerance must be between 0° and 90° and its centre finite");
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
        const SeamFit fit = fitSeam(shape, samples, result.symmetryTurn);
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
    result.symmetryTurn = 2.0 * std::numbers::pi / segments;
    result.seam = fitSeam(shape, options.pose.gapSamples, result.symmetryTurn);
    constexpr double kSeamBinds = 1.25;  // the material gap within 25 % of its bound
    constexpr double kSeamNoise = 0.01;  // [mm] below this a bound says nothing
    if (result.seam.rms > kSeamNoise && result.materialGapRms <= kSeamBinds * result.seam.rms) {
        result.binding.emplace_back("the seam");
    }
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
