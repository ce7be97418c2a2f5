#pragma once
// An independent judge of Generate Motion's final-state verdicts (issue 37): does a design have a
// closed folded state at all? Differential evolution with restarts over the fold angle and torsion
// at the control values, the mean fold free within a band, each candidate posed by the pose
// optimiser and judged by the paper's gap; the best of each restart is verified at the export
// sampling with the rulings (focal margin), the gaps and the collisions the generator requires
// of a final state. It shares no search with the generator (no seam fit, no Subplex, no
// least-squares stage, no global phase of optimiseShape): it measures states the way
// `rotafold-cli evaluate` does and nothing else, so a closed state it finds is one the generator
// missed. Slow by design (10⁴–10⁵ evaluations a design); deterministic for a seed and any thread
// count.

#include <atomic>
#include <cstdint>
#include <string>

#include "rotafold/fold_parameters.h"
#include "rotafold/project.h"
#include "rotafold/segment_pose.h"

namespace rotafold::test {

struct ClosureOracleOptions {
    int controlValues = 5;
    double lowestMeanFold = 40.0 * 3.14159265358979323846 / 180.0;    // the band searched [rad]
    double highestMeanFold = 176.0 * 3.14159265358979323846 / 180.0;  // [rad]
    double foldAngleMin = 1.0 * 3.14159265358979323846 / 180.0;       // each control value [rad]
    double foldAngleMax = 176.0 * 3.14159265358979323846 / 180.0;
    double torsionBound = 0.02;                             // [1/mm], the generator's
    double focalMargin = 0.06;                              // the generator's final-state margin
    double meanGapTolerance = 0.25, maxGapTolerance = 1.0;  // [mm], the defaults
    double contactTolerance = 0.1;                          // [mm], the paper thickness
    int searchCreaseSamples = 81;  // the search's sampling; the verdict is at the export's 161
    int population = 40;
    int generations = 150;
    int restarts = 3;  // independent populations; the search stops at the first closed state
    std::uint64_t seed = 1;
    int threads = 1;  // a generation's candidates side by side; the same result for any count
};

struct ClosureOracleResult {
    bool closes = false;  // a state within every tolerance at the export sampling
    FoldParameters fold;  // the best state found (closed, or the least open)
    SegmentPose pose;
    double meanFold = 0.0;           // [rad]
    double gap = 0.0, maxGap = 0.0;  // [mm] at the export sampling, its pose optimised
    double collisionDepth = 0.0;     // [mm]
    double focalMargin = 0.0;
    bool rulingsValid = false;
    int evaluations = 0;
    double seconds = 0.0;
    std::string describe() const;  // one line for a test's failure message
};

ClosureOracleResult searchClosedState(const Project& design, const ClosureOracleOptions& options,
                                      const std::atomic<bool>* cancel = nullptr);

}  // namespace rotafold::test
