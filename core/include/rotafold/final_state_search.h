#pragma once
// A global search for a closed final state within a band of mean folds (beyond the paper;
// MATH.md §10, closed-state search). Generate Motion's final-state search is local: from the
// designer's naive guess it explores fold slopes of ±12° and torsion of a few 1e-3 /mm, and a
// design may close only with a strongly graded fold and torsion near its bound (issue 37: one
// design closes at 80.9° … 160.9° along the crease with τ up to 0.02 /mm). This search spreads
// over the whole box: the mean fold anywhere in the band, each control value's fold up to ±60°
// from it, each torsion up to its bound. Every candidate is built, its rulings measured, posed
// by the pose optimiser and judged by the paper's gap in units of the tolerances; a candidate
// that closes is checked for collisions, and one whose path from the flat key keeps valid
// rulings is preferred. The optimiser is nlopt's controlled random search with local mutation
// (CRS2-LM, Kaelo & Ali 2006), several seeded runs side by side: the result is the same for
// any thread count.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "rotafold/fold_parameters.h"
#include "rotafold/segment_builder.h"
#include "rotafold/segment_pose.h"
#include "rotafold/shape_optimizer.h"

namespace rotafold {

struct ClosedStateSearchOptions {
    double lowestMeanFold = 0.0;   // the band [rad]
    double highestMeanFold = 0.0;  // [rad]
    // Among closed states, those nearer this mean fold are preferred (up to a tenth of a
    // tolerance, at the band's point farthest from it; it may lie outside the band) [rad].
    double preferredMeanFold = 0.0;
    std::size_t controlValues = 5;
    int runs = 2;                  // independent seeded runs, the best kept (ties: the earlier)
    unsigned seed = 1;             // run r uses nlopt's generator seeded with (seed, r)
    int evaluationsPerRun = 4000;  // candidates judged per run
    // Candidates are judged at a coarser sampling than the caller's (the best of each run is
    // judged again at the verification sampling): crease samples, gap samples and the pose
    // optimiser's iterations.
    int searchCreaseSamples = 81;
    int searchGapSamples = 50;
    int searchPoseIterations = 60;
    double meanGapTolerance = 0.25, maxGapTolerance = 1.0;  // [mm]
    int threads = 1;  // runs side by side (0: one per core); the same result for any count
    // When set: the penalty (0: none) of a closed candidate's path from the key before, e.g. its
    // interpolated frames' rulings (the generator's). Called from the searching threads.
    std::function<double(const FoldParameters&)> pathPenalty;
    // Called with the evaluations done so far and planned; serialised.
    std::function<void(int done, int planned)> progress;

    void validate() const;  // throws InvalidInputError naming the bad option
};

struct ClosedStateCandidate {
    FoldParameters fold;
    SegmentPose pose;
    double meanFold = 0.0;           // [rad]
    double gap = 0.0, maxGap = 0.0;  // [mm], at the verification sampling
    double collisionDepth = 0.0;     // [mm]
    double focalMargin = 0.0;
    bool rulingsValid = false;
    bool pathValid = false;  // the path penalty was 0 (or none asked)
    // max(gap / tolerance, max gap / max tolerance): ≤ 1 within the tolerances.
    double openness = 0.0;
    bool closes =
        false;  // within the tolerances, rulings valid with the focal margin, no collision
};

struct ClosedStateSearch {
    ClosedStateCandidate best;  // the closed one (nearest the preferred fold), else the least open
    int evaluations = 0;
    double seconds = 0.0;
    bool cancelled = false;
};

// `verification` (when given, else `search`) is the sampling the best of each run is judged at;
// candidates are judged at it coarsened as the options say. `shape` gives the fold bounds, the
// torsion bound, the focal margin, the pose optimiser and the collision options. Throws
// InvalidInputError for bad options.
ClosedStateSearch searchClosedState(const SegmentBuilder& search,
                                    const SegmentBuilder* verification,
                                    const ShapeOptimizerOptions& shape,
                                    const ClosedStateSearchOptions& options,
                                    const std::atomic<bool>* cancel = nullptr);

}  // namespace rotafold
