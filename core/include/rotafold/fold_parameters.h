#pragma once
// The fold of one segment, given at evenly spaced control points along the crease (MATH.md §1.3,
// §1.5); PCHIP between them. One value means constant along the crease.

#include <cstddef>
#include <vector>

namespace rotafold {

struct FoldParameters {
    std::vector<double> foldAngle{0.0};  // ρ [rad]; > 0 valley seen from the front, < 0 mountain
    std::vector<double> torsion{0.0};    // τ [1/mm]

    bool operator==(const FoldParameters&) const = default;
    // True when every fold angle is exactly zero: the flat state.
    bool isFlat() const;
    // Throws InvalidInputError: empty lists, NaN/Inf, |ρ| >= 180°, |τ| > 1 /mm.
    void validate() const;
};

// The profiles through `controlValues` evenly spaced control points: each profile's PCHIP
// evaluated there. A constant profile stays exactly constant, a flat fold flat; otherwise the
// new PCHIP passes through the old one's values at the new points and is close, not equal, in
// between. A finer count gives the optimisers more freedom. Throws InvalidInputError for a
// count outside 1 … 1000.
FoldParameters resampleFold(const FoldParameters& fold, std::size_t controlValues);

// The ruling angles of the inverse mode (MATH.md §1.8), at evenly spaced control points.
struct RulingParameters {
    std::vector<double> leftAngle;   // βL [rad], in (0, π)
    std::vector<double> rightAngle;  // βR [rad], in (0, π)
    double foldAngleAtStart = 0.0;   // ρ(0) [rad], must not be 0

    bool operator==(const RulingParameters&) const = default;
    void validate() const;
};

}  // namespace rotafold
