#pragma once
// Developability and validity measures of a folded segment (MATH.md §2.5, §4.1), in mm and
// degrees.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "rotafold/segment_shape.h"

namespace rotafold {

// Two rulings of one side that cross inside the paper, or a ruling that hits the crease.
struct RulingCrossing {
    Side side = Side::Left;
    int first = 0;            // ruling index
    int second = 0;           // the other ruling, or the crease interval when withCrease
    bool withCrease = false;  // "ruling hits crease"
    Eigen::Vector2d location = Eigen::Vector2d::Zero();  // on the flat pattern [mm]
};

// The continuous (focal) test: neighbouring rulings meet at v* along the ruling.
struct FocalCheck {
    int violations = 0;  // samples with 0 < v* < ℓ
    // min (v* − ℓ)/ℓ over samples with v* > 0 and ℓ > 0; +inf when no ruling converges.
    double margin = std::numeric_limits<double>::infinity();
};

struct SegmentMetrics {
    double flatnessMax = 0.0;       // flat_vp [mm]
    double angleSumErrorMax = 0.0;  // |Σ corner angles − 360°| at interior crease vertices [deg]
    double isometryMax = 0.0;       // max |3D − 2D| over all vertex pairs of every face [mm]
    double foldErrorMax = 0.0;      // mesh dihedral vs requested ρ [deg]
    std::vector<RulingCrossing> crossings;
    FocalCheck focal;
    int tangentRulings = 0;
    bool foldInfeasible = false;

    int rulingCrossingCount() const { return static_cast<int>(crossings.size()); }
    // No crossing, no focal violation, no tangent ruling, a feasible fold.
    bool valid() const;
};

double maxFlatness(const SegmentShape& shape);
double maxAngleSumError(const SegmentShape& shape);
double maxIsometryError(const SegmentShape& shape);
double maxFoldError(const SegmentShape& shape);
std::vector<RulingCrossing> findRulingCrossings(const SegmentShape& shape);
FocalCheck checkFocalDistances(const SegmentShape& shape);

SegmentMetrics measureSegment(const SegmentShape& shape);
// The ruling measures alone (crossings, focal check, tangent rulings, feasibility): all that
// valid() and the searches' ruling penalties read; the developability measures, which no search
// reads, stay 0.
SegmentMetrics measureRulings(const SegmentShape& shape);

}  // namespace rotafold
