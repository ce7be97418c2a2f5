#pragma once
// How the closed-state search (final_state_search.cpp) and the repair search (repair.cpp) judge a
// candidate final state: built, its rulings measured, posed, its gap in units of the tolerances,
// collisions checked near closing, its path as a preference (MATH.md §10, closed-state search).
// Private to the core.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <nlopt.hpp>
#include <vector>

#include "rotafold/collision.h"
#include "rotafold/error.h"
#include "rotafold/final_state_search.h"
#include "rotafold/metrics.h"
#include "rotafold/pose_optimizer.h"
#include "shape_penalties.h"

namespace rotafold::detail::band {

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

// What candidates are judged at: the judge's sampling and the pose optimiser coarsened as the
// options say (the bests are judged again at the full ones).
inline Sampling candidateSampling(Sampling judge, const ClosedStateSearchOptions& options) {
    judge.creaseSamples = std::min(judge.creaseSamples, options.searchCreaseSamples);
    judge.gapSamples = std::min(judge.gapSamples, options.searchGapSamples);
    return judge;
}
inline PoseOptimizerOptions candidatePoseOptions(PoseOptimizerOptions pose,
                                                 const ClosedStateSearchOptions& options) {
    pose.gapSamples = std::min(pose.gapSamples, options.searchGapSamples);
    pose.maxIterations = std::min(pose.maxIterations, options.searchPoseIterations);
    return pose;
}

// The box of x (below) appended to `lower` and `upper`: the band's mean folds [deg], the fold
// deviations ±kFoldSpread, the torsion ±torsionBound [1e-3/mm].
inline void appendBandBox(const ClosedStateSearchOptions& options, double torsionBound,
                          std::vector<double>& lower, std::vector<double>& upper) {
    const std::size_t m = options.controlValues;
    lower.push_back(options.lowestMeanFold * kDegrees);
    upper.push_back(options.highestMeanFold * kDegrees);
    lower.insert(lower.end(), m, -kFoldSpread);
    upper.insert(upper.end(), m, kFoldSpread);
    lower.insert(lower.end(), m, -torsionBound);
    upper.insert(upper.end(), m, torsionBound);
}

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
                const double depth =
                    c.collisionDepth / std::max(1e-3, m_shape.collisions.contactTolerance);
                cost = m_continuousCollisions ? std::max(cost, kCollisionCheckedBelow) + depth
                                              : cost + kCollision + depth;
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

    // A colliding candidate costs the check's threshold plus its depth in contact tolerances
    // (continuous where the check begins) instead of a step of kCollision: a local search then
    // slides out of the collision instead of stopping at the threshold (the repair's searches
    // stopped at exactly 1.1 tolerances on corpus d10 with the step).
    void setCollisionsContinuous(bool continuous) { m_continuousCollisions = continuous; }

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
    bool m_continuousCollisions = false;
    int m_evaluations = 0;
    double m_bestCost = std::numeric_limits<double>::infinity();
    std::vector<double> m_best;
};

}  // namespace rotafold::detail::band
