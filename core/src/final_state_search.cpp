#include "rotafold/final_state_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <numbers>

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

// How far each control value's fold may stray from the mean [deg].
constexpr double kFoldSpread = 60.0;
// The cost's parts, in units of one tolerance: a candidate within the tolerances costs at most 1,
// and any broken requirement costs more than any gap it could save.
constexpr double kInvalidRulings = 4.0;
constexpr double kFocalShort = 2.0;  // plus 10 per unit of margin missing
constexpr double kCollision = 2.0;   // plus the depth in contact tolerances
constexpr double kPath = 0.05;       // a closed state whose path has invalid frames: a preference
constexpr double kOutsideBounds = 0.5;  // per degree beyond the fold bounds
constexpr double kPreference = 0.1;     // across the whole band, towards the preferred fold
// Collisions (3 ms a check) are checked for the candidates this near closing. (Checking from 2
// tolerances on moved the searches' cliff there: CRS2 then contracted onto unchecked states just
// above it, openness 1.94–1.97 on the five-segment design.)
constexpr double kCollisionCheckedBelow = 1.0 + kPreference;

// One run's problem over x = (mean fold [deg], fold deviations [deg], torsion [1e-3/mm]): the
// fold is mean + deviation − mean(deviations), so the band is the mean's bound.
class BandProblem {
public:
    // `pose` is how candidates are posed; `counted` (when set) is called after each evaluation.
    BandProblem(const SegmentBuilder& builder, const ShapeOptimizerOptions& shape,
                const PoseOptimizerOptions& pose, const ClosedStateSearchOptions& options,
                const std::atomic<bool>* cancel, std::function<void()> counted = {})
        : m_builder(builder),
          m_shape(shape),
          m_options(options),
          m_cancel(cancel),
          m_counted(std::move(counted)),
          m_poses([&] {
              PoseOptimizerOptions reproducible = pose;
              reproducible.maxSeconds = 600.0;  // the iterations bound the work
              return reproducible;
          }()) {}

    std::size_t size() const { return 1 + 2 * m_options.controlValues; }

    FoldParameters foldOf(const std::vector<double>& x) const {
        const std::size_t m = m_options.controlValues;
        double mean = 0.0;
        for (std::size_t j = 0; j < m; ++j) {
            mean += x[1 + j] / static_cast<double>(m);
        }
        FoldParameters fold;
        fold.foldAngle.clear();
        fold.torsion.clear();
        for (std::size_t j = 0; j < m; ++j) {
            fold.foldAngle.push_back((x[0] + x[1 + j] - mean) / kDegrees);
            fold.torsion.push_back(x[1 + m + j] * kTorsionUnit);
        }
        return fold;
    }

    // The candidate judged at `builder` (the search's, or the verification's).
    ClosedStateCandidate judge(const SegmentBuilder& builder, FoldParameters fold, double& cost) {
        ClosedStateCandidate c;
        double outside = 0.0;  // [deg] beyond the fold bounds: built clamped, penalised
        for (double& rho : fold.foldAngle) {
            const double clamped = std::clamp(rho, m_shape.foldAngleMin, m_shape.foldAngleMax);
            outside += std::abs(rho - clamped) * kDegrees;
            rho = clamped;
        }
        for (double rho : fold.foldAngle) {
            c.meanFold += rho / static_cast<double>(fold.foldAngle.size());
        }
        c.fold = fold;
        cost = std::numeric_limits<double>::infinity();
        try {
            builder.build(fold, {}, m_built);
        } catch (const Error&) {
            return c;
        }
        const SegmentMetrics rulings = measureRulings(m_built);
        c.rulingsValid = rulings.valid();
        c.focalMargin = rulings.focal.margin;
        const PoseOptimization posed = m_poses.optimize(m_built, builder.pattern(), SegmentPose{});
        c.pose = posed.pose;
        c.gap = posed.gapAfter;
        c.maxGap = posed.maxGapAfter;
        c.openness =
            std::max(c.gap / m_options.meanGapTolerance, c.maxGap / m_options.maxGapTolerance);
        cost = c.openness + kOutsideBounds * outside;
        if (!c.rulingsValid) {
            cost += kInvalidRulings + detail::kPerCrossing * rulings.rulingCrossingCount();
        } else if (c.focalMargin < m_shape.focalMargin) {
            cost += kFocalShort + 10.0 * (m_shape.focalMargin - c.focalMargin);
        }
        // At most kPreference, wherever the preferred fold lies (inside the band or not).
        const double farthest =
            std::max({1e-9, m_options.highestMeanFold - m_options.lowestMeanFold,
                      std::abs(m_options.highestMeanFold - m_options.preferredMeanFold),
                      std::abs(m_options.lowestMeanFold - m_options.preferredMeanFold)});
        cost += kPreference *
                std::min(1.0, std::abs(c.meanFold - m_options.preferredMeanFold) / farthest);
        c.pathValid = !m_options.pathPenalty;
        // Collisions and the path only for a candidate near closing.
        bool collisionsChecked = false;
        if (cost <= kCollisionCheckedBelow) {
            collisionsChecked = true;
            c.collisionDepth = findCollisions(m_built, c.pose, builder.pattern().segmentCount(),
                                              m_shape.collisions)
                                   .maxDepth;
            if (c.collisionDepth > 0.0) {
                cost += kCollision +
                        c.collisionDepth / std::max(1e-3, m_shape.collisions.contactTolerance);
            } else if (m_options.pathPenalty) {
                c.pathValid = m_options.pathPenalty(fold) <= 0.0;
                cost += c.pathValid ? 0.0 : kPath;
            }
        }
        // (A candidate that would close always had its collisions checked: its cost is at most
        // 1 + kPreference < kCollisionCheckedBelow.)
        c.closes = collisionsChecked && c.openness <= 1.0 && outside == 0.0 && c.rulingsValid &&
                   c.focalMargin >= m_shape.focalMargin && c.collisionDepth == 0.0;
        return c;
    }

    double evaluate(const std::vector<double>& x) {
        if (m_cancel && m_cancel->load()) {
            throw nlopt::forced_stop();
        }
        double cost = 0.0;
        ClosedStateCandidate c = judge(m_builder, foldOf(x), cost);
        ++m_evaluations;
        if (cost < m_bestCost) {
            m_bestCost = cost;
            m_best = x;
        }
        if (m_counted) {
            m_counted();
        }
        return cost;
    }

    int evaluations() const { return m_evaluations; }
    const std::vector<double>& best() const { return m_best; }

private:
    const SegmentBuilder& m_builder;
    const ShapeOptimizerOptions& m_shape;
    const ClosedStateSearchOptions& m_options;
    const std::atomic<bool>* m_cancel;
    std::function<void()> m_counted;
    PoseOptimizer m_poses;
    SegmentShape m_built;
    int m_evaluations = 0;
    double m_bestCost = std::numeric_limits<double>::infinity();
    std::vector<double> m_best;
};

}  // namespace

void ClosedStateSearchOptions::validate() const {
    if (!(std::isfinite(lowestMeanFold) && std::isfinite(highestMeanFold) &&
          lowestMeanFold <= highestMeanFold && lowestMeanFold >= 0.0 &&
          highestMeanFold < std::numbers::pi)) {
        throw InvalidInputError(
            "closed-state search: the band of mean folds must lie in [0°, 180°), lowest first");
    }
    if (!std::isfinite(preferredMeanFold)) {
        throw InvalidInputError("closed-state search: the preferred mean fold must be finite");
    }
    if (controlValues < 2 || controlValues > 50) {
        throw InvalidInputError("closed-state search: 2 … 50 control values");
    }
    if (runs < 1 || evaluationsPerRun < 10) {
        throw InvalidInputError(
            "closed-state search: at least one run and ten evaluations per run");
    }
    if (!(meanGapTolerance > 0.0 && maxGapTolerance > 0.0 && std::isfinite(meanGapTolerance) &&
          std::isfinite(maxGapTolerance))) {
        throw InvalidInputError("closed-state search: the gap tolerances must be positive");
    }
    if (threads < 0) {
        throw InvalidInputError("closed-state search: the thread count must be >= 0");
    }
    if (searchCreaseSamples < 3 || searchGapSamples < 3 || searchPoseIterations < 1) {
        throw InvalidInputError(
            "closed-state search: at least 3 crease and gap samples and one pose iteration");
    }
}

ClosedStateSearch searchClosedState(const SegmentBuilder& search,
                                    const SegmentBuilder* verification,
                                    const ShapeOptimizerOptions& shape,
                                    const ClosedStateSearchOptions& options,
                                    const std::atomic<bool>* cancel) {
    shape.validate();
    options.validate();
    const auto began = std::chrono::steady_clock::now();
    const SegmentBuilder& judge = verification ? *verification : search;
    // Coarser than the verification (a fifth of its cost at 81 of 161 crease samples), but not as
    // coarse as the local searches' 41: strongly graded folds' rulings change between such
    // samplings, and candidates judged at 41 rarely survive the verification (measured on a
    // five-segment design, docs/dev/TESTING.md).
    Sampling coarse = judge.sampling();
    coarse.creaseSamples = std::min(coarse.creaseSamples, options.searchCreaseSamples);
    coarse.gapSamples = std::min(coarse.gapSamples, options.searchGapSamples);
    const SegmentBuilder candidates(search.pattern(), coarse);
    PoseOptimizerOptions searchPose = shape.pose;
    searchPose.gapSamples = std::min(searchPose.gapSamples, options.searchGapSamples);
    searchPose.maxIterations = std::min(searchPose.maxIterations, options.searchPoseIterations);
    const std::size_t m = options.controlValues;
    const double torsionBound = shape.torsionBound / kTorsionUnit;
    std::vector<double> lower(1 + 2 * m), upper(1 + 2 * m);
    lower[0] = options.lowestMeanFold * kDegrees;
    upper[0] = options.highestMeanFold * kDegrees;
    for (std::size_t j = 0; j < m; ++j) {
        lower[1 + j] = -kFoldSpread;
        upper[1 + j] = kFoldSpread;
        lower[1 + m + j] = -torsionBound;
        upper[1 + m + j] = torsionBound;
    }
    // Progress: the evaluations of every run, serialised.
    std::mutex progressMutex;
    int done = 0;
    const int planned = options.runs * options.evaluationsPerRun;
    std::function<void()> counted;
    if (options.progress) {
        counted = [&] {
            const std::lock_guard lock(progressMutex);
            options.progress(std::min(++done, planned), planned);
        };
    }
    struct Run {
        ClosedStateCandidate best;
        double cost = std::numeric_limits<double>::infinity();
        int evaluations = 0;
        bool cancelled = false;
    };
    std::vector<Run> runs(static_cast<std::size_t>(options.runs));
    parallelFor(options.runs, threadCount(options.threads), cancel, [&](int r, int) {
        Run& run = runs[static_cast<std::size_t>(r)];
        BandProblem problem(candidates, shape, searchPose, options, cancel, counted);
        // The start: the band's preferred fold, constant, without torsion (CRS2 adds its
        // population at random in the box, from the run's seed: nlopt's generator is per thread).
        std::vector<double> x(problem.size(), 0.0);
        x[0] = std::clamp(options.preferredMeanFold * kDegrees, lower[0], upper[0]);
        nlopt::srand(0x10000UL * options.seed + static_cast<unsigned long>(r));
        nlopt::opt solver(nlopt::GN_CRS2_LM, static_cast<unsigned>(problem.size()));
        solver.set_lower_bounds(lower);
        solver.set_upper_bounds(upper);
        solver.set_maxeval(options.evaluationsPerRun);
        solver.set_stopval(0.0);  // unreachable: the evaluations bound the work
        solver.set_min_objective(
            [](const std::vector<double>& v, std::vector<double>&, void* data) {
                return static_cast<BandProblem*>(data)->evaluate(v);
            },
            &problem);
        double value = 0.0;
        try {
            solver.optimize(x, value);
        } catch (const nlopt::forced_stop&) {
            run.cancelled = true;
        } catch (const nlopt::roundoff_limited&) {
        }
        run.evaluations = problem.evaluations();
        if (problem.best().empty()) {
            return;
        }
        // The run's best, judged again at the verification sampling.
        BandProblem verify(judge, shape, shape.pose, options, nullptr);
        run.best = verify.judge(judge, problem.foldOf(problem.best()), run.cost);
        ++run.evaluations;
    });
    ClosedStateSearch result;
    double bestCost = std::numeric_limits<double>::infinity();
    for (const Run& run : runs) {
        result.evaluations += run.evaluations;
        result.cancelled = result.cancelled || run.cancelled;
        if (run.cost < bestCost) {
            bestCost = run.cost;
            result.best = run.best;
        }
    }
    result.cancelled = result.cancelled || (cancel && cancel->load());
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return result;
}

}  // namespace rotafold
