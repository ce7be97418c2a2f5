#pragma once
// Designing a key frame by its rulings (MATH.md §1.9): the ruling angles at evenly spaced ruling
// control points are the user's input, and the key frame's fold angle and torsion control values
// are the ones whose rulings (§1.7) match them.
//
// Why a fit and not the continuous inverse mode (§1.8) alone: a key frame's fold is M PCHIP
// control values, and the rulings of such a fold are not PCHIP curves through their values at
// the control points. Integrating the inverse mode through the given rulings and sampling the
// fold at the control points would give a key frame whose own rulings differ from the given ones
// (by degrees at M = 5) and would not even reproduce a key frame from its own rulings. The fit
// finds the fold whose rulings are the given ones where such a fold exists (then exactly, to
// round-off) and the nearest one otherwise; the inverse mode gives it its starting point.

#include <optional>
#include <string>

#include "rotafold/crease_pattern.h"
#include "rotafold/fold_parameters.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

// Ruling angles closer to the crease than this are refused (§2.4's tangent threshold).
inline constexpr double kMinRulingAngleDegrees = 2.0;
// The most ruling control points a design may have (a handle per point and side in the editor).
inline constexpr int kMaxRulingControlPoints = 161;
// The most fold control values the fit handles (its normal equations are dense).
inline constexpr int kMaxFittedFoldControlValues = 161;

// Arc length of ruling control point `index` of `count` evenly spaced along a crease of `length`.
double rulingControlArcLength(int index, int count, double length);

// The ruling angles of `fold` at `count` evenly spaced points along the crease, exactly as the
// segment builder computes them at a crease sample with the same arc length (§1.7 and the
// degenerate rules of §2). A flat fold has no rulings of its own: its angles are the limit along
// `flatLimitDirection` (§2.3), or 90° without one. foldAngleAtStart is the fold's ρ(0).
RulingParameters rulingsOfFold(const CreasePattern& pattern, const FoldParameters& fold, int count,
                               const std::optional<FoldParameters>& flatLimitDirection = {});

// One handle of the design: a ruling control point on one side of the crease.
struct RulingHandle {
    int index = 0;
    Side side = Side::Left;
    bool operator==(const RulingHandle&) const = default;
};

struct RulingFitOptions {
    // The handle the user is turning: the fit meets it (to 0.01°) before it spreads what cannot
    // be met over the other handles. Without one, every handle weighs the same.
    std::optional<RulingHandle> emphasised;
};

struct RulingFit {
    FoldParameters fold;          // the key frame's fold angle and torsion control values
    RulingParameters achieved;    // the rulings of `fold` at the design's control points
    double worstDeviation = 0.0;  // max |achieved − design| [rad]
    RulingHandle worstHandle;     // where it occurs
    int iterations = 0;
};

// Default tolerance of `exactlyMet`: the design counts as met when no ruling is off by more.
inline constexpr double kRulingFitTolerance = 1e-9;  // [rad]

// Finds the fold (with `start`'s number of control values) whose rulings match `design` at its
// control points, keeping the fold angle at the crease start at design.foldAngleAtStart (the
// rulings do not determine the fold's size near the flat state, §1.8). Starts from `start` (so
// that a drag moves the fold continuously) and from the inverse mode's fold, and keeps the
// better. Deterministic. Throws InvalidInputError for a design it cannot take (sizes, angles
// outside [2°, 178°], a flat anchor, too many control values) and GeometryError with the reason
// when no fold makes the rulings (they need a fold of 180° or more, or the emphasised handle
// cannot be reached).
RulingFit fitFoldToRulings(const CreasePattern& pattern, const RulingParameters& design,
                           const FoldParameters& start, const RulingFitOptions& options = {});

// Checks a design's shape: equal, non-empty left and right lists of at most
// kMaxRulingControlPoints angles in [2°, 178°] and a fold angle at the start in (0°, 180°) in
// magnitude. Throws InvalidInputError naming the offending value.
void validateRulingDesign(const RulingParameters& design);

// The design with `count` control points: its PCHIP curves evaluated there (the same
// interpolation the crease editor draws between the handles). Throws InvalidInputError for a
// count outside 1 … kMaxRulingControlPoints.
RulingParameters resampleRulings(const RulingParameters& design, int count);

// "left ruling 3" — how messages name a handle.
std::string describeHandle(const RulingHandle& handle);

}  // namespace rotafold
