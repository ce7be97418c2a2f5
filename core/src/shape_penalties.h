#pragma once
// The exact penalties the shape searches share (shape_optimizer.cpp, seam_closure.cpp), in
// millimetres of gap: a constraint broken costs more than any gap it could save.

#include <algorithm>
#include <numbers>

#include "rotafold/metrics.h"

namespace rotafold::detail {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr double kTorsionUnit = 1e-3;  // the torsion variables are in 1e-3 /mm
constexpr double kInvalidRulings = 5.0;
constexpr double kPerCrossing = 0.1;
constexpr double kFocalMarginWeight = 20.0;
constexpr double kBoundWeight = 10.0;  // per degree outside the fold bounds
constexpr double kUnbuildable = 1e3;

// Invalid rulings (crossings, focal violations, tangent rulings) and a focal margin short of the
// required one.
inline double rulingPenalty(const SegmentMetrics& metrics, double requiredFocalMargin) {
    double penalty = 0.0;
    if (!metrics.valid()) {
        penalty += kInvalidRulings + kPerCrossing * metrics.rulingCrossingCount() +
                   kPerCrossing * metrics.focal.violations;
    }
    if (metrics.focal.margin < requiredFocalMargin) {
        penalty += kFocalMarginWeight * (requiredFocalMargin - metrics.focal.margin);
    }
    return penalty;
}

// Σ of squared second differences of `count` values.
inline double secondDifferences(const double* values, std::size_t count) {
    double sum = 0.0;
    for (std::size_t j = 1; j + 1 < count; ++j) {
        const double d = values[j - 1] - 2.0 * values[j] + values[j + 1];
        sum += d * d;
    }
    return sum;
}

}  // namespace rotafold::detail
