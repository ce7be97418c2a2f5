#include "rotafold/final_state_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <numbers>

#include "band_problem.h"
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
using detail::band::BandProblem;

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
    const SegmentBuilder candidates(search.pattern(),
                                    detail::band::candidateSampling(judge.sampling(), options));
    const PoseOptimizerOptions searchPose = detail::band::candidatePoseOptions(shape.pose, options);
    std::vector<double> lower, upper;
    detail::band::appendBandBox(options, shape.torsionBound / kTorsionUnit, lower, upper);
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
