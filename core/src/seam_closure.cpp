#include "rotafold/seam_closure.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <sstream>

#include "low_discrepancy.h"
#include "rotafold/collision.h"
#include "rotafold/error.h"
#include "rotafold/metrics.h"
#include "rotafold/parallel.h"
#include "rotafold/pose_optimizer.h"
#include "shape_penalties.h"

namespace rotafold {

namespace {

using detail::kDegrees;
using detail::kTorsionUnit;

// The seam objective of one mean-fold level over y = (ρ deviations [deg], τ [1e-3/mm]): the
// seam bound and shift (mm) plus the turn's error, the rulings' and the bounds' penalties and
// the smoothness regulariser. The deviations' mean is removed, so the level is held exactly.
class LevelProblem {
public:
    LevelProblem(const SegmentBuilder& builder, std::size_t foldCount, double level,
                 const ShapeOptimizerOptions& shape, const SeamClosureOptions& options,
                 double symmetryTurn, const std::atomic<bool>* cancel)
        : m_builder(builder),
          m_foldCount(foldCount),
          m_level(level * kDegrees),
          m_shape(shape),
          m_options(options),
          m_symmetryTurn(symmetryTurn),
          m_cancel(cancel) {}

    FoldParameters foldOf(const std::vector<double>& y) const {
        double mean = 0.0;
        for (std::size_t j = 0; j < m_foldCount; ++j) {
            mean += y[j];
        }
        mean /= static_cast<double>(m_foldCount);
        FoldParameters fold;
        fold.foldAngle.clear();  // (one zero by default)
        fold.torsion.clear();
        for (std::size_t j = 0; j < m_foldCount; ++j) {
            fold.foldAngle.push_back((m_level + y[j] - mean) / kDegrees);
        }
        for (std::size_t j = m_foldCount; j < y.size(); ++j) {
            fold.torsion.push_back(y[j] * kTorsionUnit);
        }
        return fold;
    }

    double evaluate(const std::vector<double>& y) {
        if (m_cancel && m_cancel->load()) {
            throw nlopt::forced_stop();
        }
        FoldParameters fold = foldOf(y);
        double outside = 0.0;  // [deg] beyond the fold bounds: built clamped, penalised
        for (double& rho : fold.foldAngle) {
            const double clamped = std::clamp(rho, m_shape.foldAngleMin, m_shape.foldAngleMax);
            outside += std::abs(rho - clamped) * kDegrees;
            rho = clamped;
        }
        double cost =
            detail::kBoundWeight * outside +
            m_shape.smoothnessWeight *
                (detail::secondDifferences(y.data(), m_foldCount) +
                 detail::secondDifferences(y.data() + m_foldCount, y.size() - m_foldCount));
        try {
            m_builder.build(fold, {}, m_built);
        } catch (const Error&) {
            return detail::kUnbuildable + cost;
        }
        cost += detail::rulingPenalty(measureRulings(m_built), m_shape.focalMargin);
        return cost +
               fitSeam(m_built, m_shape.pose.gapSamples, m_symmetryTurn, m_options.turnWeight)
                   .closure;
    }

private:
    const SegmentBuilder& m_builder;
    std::size_t m_foldCount;
    double m_level;  // [deg]
    const ShapeOptimizerOptions& m_shape;
    const SeamClosureOptions& m_options;
    double m_symmetryTurn;  // [rad]
    const std::atomic<bool>* m_cancel;
    SegmentShape m_built;
};

// The start shapes of one level (y as LevelProblem takes it): the 4 narrow starts of old —
// torsion levels of both signs, each with a fold slope along the crease (alternating in sign) —
// and `globalSamplesPerLevel` shapes spread over the whole box on Roberts' R5 low-discrepancy
// sequence: fold slope (±60° from the first to the last control value) and bend (±30°), torsion
// level, slope and bend (up to the bound). Closed states of strongly graded folds with torsion
// near its bound exist (issue 37: a design's 80.9° … 160.9° with τ up to 0.02 /mm) that no
// local search from a near-constant start reaches.
std::vector<std::vector<double>> levelStarts(std::size_t foldCount, double torsionBound,
                                             const SeamClosureOptions& options) {
    const std::size_t size = 2 * foldCount;
    const double middle = 0.5 * static_cast<double>(foldCount - 1);
    std::vector<std::vector<double>> starts;
    for (int s = 0; s < options.startsPerLevel; ++s) {
        std::vector<double> y(size, 0.0);
        for (std::size_t j = 0; j < foldCount; ++j) {
            y[j] = (s % 2 == 1 ? 3.0 : -3.0) * (static_cast<double>(j) - middle);
            y[foldCount + j] = std::clamp(2.0 * (s - 0.5 * (options.startsPerLevel - 1)),
                                          -torsionBound, torsionBound);
        }
        starts.push_back(std::move(y));
    }
    const detail::RobertsSequence sequence(5);
    for (int k = 0; k < options.globalSamplesPerLevel; ++k) {
        double u[5];
        for (int i = 0; i < 5; ++i) {
            u[i] = 2.0 * sequence.at(k, i) - 1.0;  // in [−1, 1)
        }
        std::vector<double> y(size, 0.0);
        for (std::size_t j = 0; j < foldCount; ++j) {
            // t in [−1, 1] along the crease; the bend is 0 at the ends' mean, ±1 in the middle.
            const double t = foldCount > 1 ? static_cast<double>(j) / middle - 1.0 : 0.0;
            const double bend = 1.0 - 2.0 * t * t;
            y[j] = 30.0 * u[0] * t + 30.0 * u[1] * bend;
            y[foldCount + j] =
                std::clamp(torsionBound * (u[2] + 0.5 * u[3] * t + 0.25 * u[4] * bend),
                           -torsionBound, torsionBound);
        }
        starts.push_back(std::move(y));
    }
    return starts;
}

// The best seam at one level: every start measured, Subplex from the best `startsPerLevel` of
// them (ties: the earlier), the lowest objective kept (ties: the earlier).
std::vector<double> bestSeamAt(LevelProblem& problem, std::size_t foldCount,
                               const ShapeOptimizerOptions& shape,
                               const SeamClosureOptions& options) {
    const std::size_t size = 2 * foldCount;
    const double torsionBound = shape.torsionBound / kTorsionUnit;
    std::vector<double> lower(size, -HUGE_VAL), upper(size, HUGE_VAL);
    for (std::size_t j = foldCount; j < size; ++j) {
        lower[j] = -torsionBound;
        upper[j] = torsionBound;
    }
    const std::vector<std::vector<double>> candidates =
        levelStarts(foldCount, torsionBound, options);
    std::vector<std::pair<double, std::size_t>> measured;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        measured.emplace_back(problem.evaluate(candidates[c]), c);
    }
    std::stable_sort(measured.begin(), measured.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<double> best;
    double bestValue = std::numeric_limits<double>::infinity();
    const std::size_t starts =
        std::min(measured.size(), static_cast<std::size_t>(options.startsPerLevel));
    for (std::size_t s = 0; s < starts; ++s) {
        std::vector<double> y = candidates[measured[s].second];
        nlopt::opt solver(nlopt::LN_SBPLX, static_cast<unsigned>(size));
        solver.set_lower_bounds(lower);
        solver.set_upper_bounds(upper);
        solver.set_initial_step(2.0);
        solver.set_xtol_abs(1e-4);
        solver.set_maxeval(options.evaluationsPerStart);
        solver.set_min_objective(
            [](const std::vector<double>& v, std::vector<double>&, void* data) {
                return static_cast<LevelProblem*>(data)->evaluate(v);
            },
            &problem);
        double value = std::numeric_limits<double>::infinity();
        try {
            solver.optimize(y, value);
        } catch (const nlopt::roundoff_limited&) {
            value = problem.evaluate(y);
        }  // forced_stop (cancel) propagates
        if (value < bestValue) {
            bestValue = value;
            best = y;
        }
    }
    return best;
}

}  // namespace

std::string formatDegrees(double radians) {
    char text[32];
    const auto end =
        std::to_chars(text, text + sizeof text, radians * kDegrees, std::chars_format::fixed, 1)
            .ptr;
    return std::string(text, end) + "°";
}

void SeamClosureOptions::validate() const {
    if (!(levelStep > 1e-3 && levelStep < 3.14159265358979323846) ||
        !(lowestLevel >= 0.0 && lowestLevel < 3.14159265358979323846)) {
        throw InvalidInputError(
            "seam closure: the level step must be in (0.06°, 180°) and the "
            "lowest level in [0°, 180°)");
    }
    if (startsPerLevel < 1 || evaluationsPerStart < 1 || globalSamplesPerLevel < 0) {
        throw InvalidInputError(
            "seam closure: at least one start per level and one evaluation per start");
    }
    for (double value : {turnWeight, meanGapTolerance, maxGapTolerance, repairableDepth}) {
        if (!(std::isfinite(value) && value >= 0.0)) {
            throw InvalidInputError("seam closure: weights and tolerances must be finite and >= 0");
        }
    }
    if (threads < 0) {
        throw InvalidInputError("seam closure: the thread count must be >= 0");
    }
}

SeamClosureSearch findSeamClosures(const SegmentBuilder& builder, const FoldParameters& design,
                                   const ShapeOptimizerOptions& shape,
                                   const SeamClosureOptions& options,
                                   const std::atomic<bool>* cancel,
                                   const SegmentBuilder* verification) {
    shape.validate();
    options.validate();
    design.validate();
    const auto began = std::chrono::steady_clock::now();
    SeamClosureSearch result;
    result.symmetryTurn = builder.pattern().segmentAngle();
    const std::size_t foldCount = design.foldAngle.size();
    double asked = 0.0;
    for (double rho : design.foldAngle) {
        asked += rho / static_cast<double>(foldCount);
    }
    // Levels on a grid through the asked mean fold, within [lowestLevel, the fold bounds].
    const double lowest = std::max(options.lowestLevel, shape.foldAngleMin);
    const double highest = shape.foldAngleMax;
    std::vector<double> levels;
    for (int k = static_cast<int>(std::floor((lowest - asked) / options.levelStep));
         asked + k * options.levelStep <= highest; ++k) {
        const double level = asked + k * options.levelStep;
        if (level >= lowest) {
            levels.push_back(level);
        }
    }
    result.levels.resize(levels.size());
    const SegmentBuilder& judge = verification ? *verification : builder;
    std::mutex progressMutex;
    int levelsDone = 0;
    parallelFor(
        static_cast<int>(levels.size()), threadCount(options.threads), cancel, [&](int k, int) {
            SeamClosureLevel& level = result.levels[static_cast<std::size_t>(k)];
            level.meanFold = levels[static_cast<std::size_t>(k)];
            LevelProblem problem(builder, foldCount, level.meanFold, shape, options,
                                 result.symmetryTurn, cancel);
            try {
                level.fold = problem.foldOf(bestSeamAt(problem, foldCount, shape, options));
            } catch (const nlopt::forced_stop&) {
                return;  // cancelled: the level stays unmeasured
            }
            for (double& rho : level.fold.foldAngle) {
                rho = std::clamp(rho, shape.foldAngleMin, shape.foldAngleMax);
            }
            try {
                const SegmentShape searched = builder.build(level.fold);
                level.seam = fitSeam(searched, shape.pose.gapSamples, result.symmetryTurn,
                                     options.turnWeight);
                const SegmentShape built = judge.build(level.fold);
                const SegmentMetrics metrics = measureRulings(built);
                level.rulingsValid = metrics.valid() && metrics.focal.margin >= shape.focalMargin;
                PoseOptimizer poses(shape.pose);
                const PoseOptimization pose = poses.optimize(built, judge.pattern(), SegmentPose{});
                level.pose = pose.pose;
                level.gap = pose.gapAfter;
                level.maxGap = pose.maxGapAfter;
                level.collisionDepth =
                    findCollisions(built, pose.pose, judge.pattern().segmentCount(),
                                   shape.collisions)
                        .maxDepth;
            } catch (const Error&) {
                level.gap = level.maxGap = std::numeric_limits<double>::infinity();
                return;
            }
            level.seamCloses = level.rulingsValid && level.gap <= options.meanGapTolerance &&
                               level.maxGap <= options.maxGapTolerance;
            level.closes = level.seamCloses && level.collisionDepth <= options.repairableDepth;
            if (options.progress) {
                const std::lock_guard lock(progressMutex);
                options.progress(++levelsDone, static_cast<int>(levels.size()));
            }
        });
    for (std::size_t k = 0; k < result.levels.size(); ++k) {
        if (result.levels[k].closes) {
            result.closing.push_back(static_cast<int>(k));
        }
    }
    std::stable_sort(result.closing.begin(), result.closing.end(), [&](int a, int b) {
        return std::abs(result.levels[static_cast<std::size_t>(a)].meanFold - asked) <
               std::abs(result.levels[static_cast<std::size_t>(b)].meanFold - asked);
    });
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return result;
}

std::string SeamClosureSearch::summary(double askedMeanFold) const {
    std::ostringstream out;
    out.precision(3);
    const auto degrees = formatDegrees;
    if (!closing.empty()) {
        const SeamClosureLevel& level = levels[static_cast<std::size_t>(closing.front())];
        out << "its seam closes at a mean fold of " << degrees(level.meanFold) << " (asked "
            << degrees(askedMeanFold) << "): mean gap " << level.gap << " mm, max " << level.maxGap
            << " mm";
        if (level.collisionDepth > 0.0) {
            out << ", segments touching " << level.collisionDepth << " mm deep";
        }
        return out.str();
    }
    // No level closes: where the seam closes with the segments through each other, or the best.
    double lowClosed = 0.0, highClosed = 0.0, shallowest = std::numeric_limits<double>::infinity();
    bool anyClosed = false;
    const SeamClosureLevel* best = nullptr;
    for (const SeamClosureLevel& level : levels) {
        if (level.seamCloses) {
            lowClosed = anyClosed ? lowClosed : level.meanFold;
            highClosed = level.meanFold;
            shallowest = std::min(shallowest, level.collisionDepth);
            anyClosed = true;
        }
        if (level.rulingsValid && (!best || level.gap < best->gap)) {
            best = &level;
        }
    }
    if (anyClosed) {
        out << "no fold closes it: its seam closes at mean folds of " << degrees(lowClosed)
            << (highClosed > lowClosed ? "–" + degrees(highClosed) : std::string()) << " (asked "
            << degrees(askedMeanFold) << ") only with its segments passing through each other ("
            << shallowest << " mm deep or more)";
    } else if (best) {
        out << "no fold closes its seam: the closest, at a mean fold of " << degrees(best->meanFold)
            << ", leaves a mean gap of " << best->gap << " mm (max " << best->maxGap
            << " mm; seam bound " << best->seam.rms << " mm)";
    } else {
        out << "no fold closes its seam with valid rulings";
    }
    return out.str();
}

}  // namespace rotafold
