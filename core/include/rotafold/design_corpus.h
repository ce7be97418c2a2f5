#pragma once
// A seeded corpus of designs made the way a new user makes them: an example's pattern with N,
// the boundary curvature k2D, the rim and the crease curvature changed, a flat key frame and a
// naive final key frame (constant fold angle, zero torsion, identity pose). Generate Motion is
// judged over such designs rather than over the bundled examples it was developed on.
//
// The draws are portable: a SplitMix64 stream mapped to doubles by hand, so a seed gives the
// same designs on every compiler and machine (std::uniform_real_distribution does not).

#include <cstdint>
#include <string>
#include <vector>

#include "rotafold/crease_pattern.h"
#include "rotafold/project.h"

namespace rotafold {

struct DesignCorpusOptions {
    std::uint64_t seed = 1;
    int count = 20;
    // The ranges the designs are spread over (stratified: every part of each range is drawn).
    int minSegments = 4, maxSegments = 16;
    double maxBoundaryCurvature = 0.002;  // |k2D| [1/mm]
    int maxCreaseControlValues = 3;       // 1 … this many crease curvature values
    double minFinalFold = 80.0 * 3.14159265358979323846 / 180.0;   // [rad]
    double maxFinalFold = 140.0 * 3.14159265358979323846 / 180.0;  // [rad]
    int frameCount = 120;
    int foldControlValues = 5;  // fold-angle and torsion values of both key frames

    void validate() const;  // throws InvalidInputError naming the bad option
};

// What a corpus design was drawn with, for its report.
struct CorpusDesign {
    int index = 0;
    std::string name;  // e.g. "d07-N11-arc-k+0.0013-c2-f117"
    Project project;
    double finalFold = 0.0;  // [rad], constant along the crease in the naive final key frame
};

// The crease start angle θ0 at which the crease of `spec` ends on the middle of the rim (the
// segment's axis of symmetry), found by bisection; throws GeometryError when no start angle
// between the boundary creases does (the crease leaves through a boundary crease).
double creaseStartAngleToRimMiddle(CreasePatternSpec spec);

// `options.count` designs; design k depends only on the seed and k (a larger count adds designs
// and keeps the first ones). Throws InvalidInputError for bad options.
std::vector<CorpusDesign> makeDesignCorpus(const DesignCorpusOptions& options);

}  // namespace rotafold
