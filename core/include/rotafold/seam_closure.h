#pragma once
// Where a design closes (beyond the paper). A segment's seam closes only when its two boundary
// creases are congruent and meet by a turn of exactly 2π/N without a shift along its axis
// (fitSeam(), gap.h). Whether some shape does that depends on the mean fold: corpus design 3's
// final key asks for 132° and it closes at 64°; design 12's seam closes only near 150–160°,
// where its segments pass through each other, and nowhere near the 117° asked. The gap search of
// optimiseShape() cannot find such a state from the asked fold — it holds the mean fold, and
// from a start whose boundary creases meet by the wrong turn it settles on congruent creases
// that still meet by it. This search asks the seam directly: at mean-fold levels spread over
// the fold bounds it minimises the seam bound plus the turn's error (closed-form Kabsch fits, no
// pose optimisation), with the rulings valid and the torsion within its bound, and then measures
// each level's best shape in full: the paper's gap at its optimised pose and its collisions.
// A level whose seam closes but whose segments pass through each other there is no folded state.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "rotafold/fold_parameters.h"
#include "rotafold/gap.h"
#include "rotafold/segment_builder.h"
#include "rotafold/segment_pose.h"
#include "rotafold/shape_optimizer.h"

namespace rotafold {

// An angle given in radians as the final state's reports show it: degrees to a tenth, "64.4°".
std::string formatDegrees(double radians);

struct SeamClosureOptions {
    double levelStep = 5.0 * 3.14159265358979323846 / 180.0;     // between mean-fold levels [rad]
    double lowestLevel = 40.0 * 3.14159265358979323846 / 180.0;  // and the fold bounds [rad]
    // Each level measures its narrow starts (torsion levels −3 … +3e-3 /mm, fold slopes ±3°,
    // `startsPerLevel` of them) and `globalSamplesPerLevel` shapes spread over the fold slope
    // and bend and the torsion up to its bound, and searches from the best `startsPerLevel`.
    int startsPerLevel = 4;
    int globalSamplesPerLevel = 256;
    int evaluationsPerStart = 2500;       // Subplex evaluations of the seam objective
    double turnWeight = kSeamTurnWeight;  // mm of seam bound per (degree of turn error)²
    // A level closes when its shape's paper gap is within these at its optimised pose [mm],
    // its rulings are valid and its segments do not pass through each other deeper than
    // `repairableDepth` (a shallow contact the gap search then clears, as at the bundled
    // sphere's 0.25 mm).
    double meanGapTolerance = 0.25;
    double maxGapTolerance = 1.0;
    double repairableDepth = 1.0;
    int threads = 1;  // levels side by side (0: one per core); the result is the same for any
    // Called with the levels done so far and their count, one call at a time, from the
    // searching threads.
    std::function<void(int done, int levels)> progress;

    void validate() const;  // throws InvalidInputError naming the bad option
};

struct SeamClosureLevel {
    double meanFold = 0.0;           // [rad]
    FoldParameters fold;             // the level's best seam
    SeamFit seam;                    // its fit at the search sampling
    bool rulingsValid = false;       // at the verification sampling, focal margin included
    SegmentPose pose;                // its optimised pose (the paper's gap)
    double gap = 0.0, maxGap = 0.0;  // [mm]
    double collisionDepth = 0.0;     // [mm], 0: none
    bool seamCloses = false;         // gap within the tolerances, rulings valid
    bool closes = false;             // and no collision deeper than repairable
};

struct SeamClosureSearch {
    std::vector<SeamClosureLevel> levels;  // by increasing mean fold
    double symmetryTurn = 0.0;             // 2π/N [rad]
    // Indices into `levels` of the levels that close, nearest the asked mean fold first.
    std::vector<int> closing;
    double seconds = 0.0;
    // One sentence for the final state's report: where the seam closes (and whether the
    // segments pass through each other there), or the best any level reached.
    std::string summary(double askedMeanFold) const;
};

// `design` gives the control-value count and the asked mean fold; `shape` the fold bounds, the
// torsion bound, the focal margin, the smoothness weight, the pose optimiser, the collision
// options and the gap samples. Throws InvalidInputError for bad options.
SeamClosureSearch findSeamClosures(const SegmentBuilder& builder, const FoldParameters& design,
                                   const ShapeOptimizerOptions& shape,
                                   const SeamClosureOptions& options = {},
                                   const std::atomic<bool>* cancel = nullptr,
                                   const SegmentBuilder* verification = nullptr);

}  // namespace rotafold
