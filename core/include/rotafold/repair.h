#pragma once
// Make It Fold (beyond the paper, whose first item of future work is an optimisation that spares
// the designer the trial and error): when no final state of a design closes, the patterns
// nearest to it that do are searched (MATH.md §10, repair). The pattern's crease curvature
// control values, start angle, boundary curvature k2D and boundary length move together with the
// final state (mean fold within a band around the asked one, fold deviations, torsion); the rim
// shape and the segment count only when allowed. "Nearest" is the flat creases' displacement:
// the RMS distance in mm between the crease and boundary crease points of the two patterns at
// the same fractions of their lengths (`patternDistance`). Each family of changes (the crease,
// the boundaries, both, another rim, another N) is searched on its own, so the alternatives
// differ in what they change: nlopt's Subplex first drives the judged cost of the closed-state
// search (final_state_search.h) under the tolerances, from the design's least open state and, when
// that does not close, from the final key frame as asked, then draws the pattern back towards the
// design while it stays closed. The result is the same for any thread count.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rotafold/crease_pattern.h"
#include "rotafold/final_state_search.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project.h"

namespace rotafold {

struct RepairOptions {
    // The final state's mean fold stays within ± this of the asked one (the final key's) [rad];
    // with freeFold anywhere from the generator's lowest seam level to its largest fold.
    double foldBand = 10.0 * 3.14159265358979323846 / 180.0;
    bool freeFold = false;
    bool allowRim = false;           // the other rim shape (straight ↔ arc) may be proposed
    bool allowSegmentCount = false;  // N − 1 and N + 1 may be proposed (N ≥ 3)
    int alternatives = 3;            // at most this many, nearest first
    // Candidates judged per family: reaching closure, then drawing back towards the design.
    int evaluationsToClose = 2500;
    int evaluationsToDrawBack = 1500;
    unsigned seed = 1;
    int threads = 0;  // families side by side (0: one per core); the same result for any count
    // Tolerances, fold bounds, collisions, sampling of the judgement: the generator's.
    MotionGenerationOptions generation;
    // Called with the work done and planned; serialised.
    std::function<void(int done, int planned)> progress;

    void validate() const;  // throws InvalidInputError naming the bad option and its range
};

// One spec field that a repair changed, for the report.
struct PatternChange {
    std::string what;  // e.g. "crease curvature at control point 2 of 5", "boundary curvature k2D"
    double from = 0.0, to = 0.0;
    std::string unit;  // "1/mm", "°", "mm", "" (segments)
};

struct RepairAlternative {
    std::string family;  // what was allowed to change: "the crease", "the boundary creases", …
    Project project;     // the design with the new pattern and its closed state as final key
    std::vector<PatternChange> changes;
    double distance = 0.0;         // patternDistance to the design [mm]
    double maxDisplacement = 0.0;  // the largest displacement of a crease point [mm]
    ClosedStateCandidate state;    // where it closes, judged at the export sampling
    int rulingCrossings = 0;
    std::string describe() const;  // one line: what changed, where it closes, its gaps
};

struct Repair {
    bool alreadyCloses = false;        // the design closes as it is (nothing changed)
    ClosedStateCandidate designState;  // the design's least open state in the band
    double lowestMeanFold = 0.0, highestMeanFold = 0.0;  // the band searched [rad]
    std::vector<RepairAlternative> alternatives;         // closing ones, nearest first
    // When none closes: the least open pattern found, and what was searched.
    std::optional<RepairAlternative> leastOpen;
    std::vector<std::string> searched;  // the families searched
    int evaluations = 0;
    double seconds = 0.0;
    bool cancelled = false;
    std::string summary() const;  // what was found, or what was searched and the best found
};

// The RMS distance [mm] between the crease points and between the boundary crease points of two
// patterns at `samples` equal fractions of their lengths (apex to rim), and the largest.
struct PatternDisplacement {
    double rms = 0.0, max = 0.0;
};
PatternDisplacement patternDistance(const CreasePattern& a, const CreasePattern& b,
                                    int samples = 33);

// Throws InvalidInputError for bad options or a project without a folded final key.
Repair repairDesign(const Project& project, const RepairOptions& options = {},
                    const std::atomic<bool>* cancel = nullptr);

}  // namespace rotafold
