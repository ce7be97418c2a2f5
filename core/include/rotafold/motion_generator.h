#pragma once
// Whole-motion optimisation (beyond the paper): from the flat and the final key frames alone,
// propose a motion whose every frame closes its gaps. The motion is walked from flat to final
// by adaptive key-framing with continuation: the worst frame (largest gap, or invalid rulings,
// or collisions) becomes a key frame whose shape is optimised starting from what the
// neighbouring keys interpolate there (optimiseShape, the frame's mean fold held), and the motion
// is evaluated again; key frames that turn out unnecessary are removed at the end, keeping their
// number small. The result is a normal, editable project.

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rotafold/final_state_search.h"
#include "rotafold/project.h"
#include "rotafold/seam_closure.h"
#include "rotafold/shape_optimizer.h"

namespace rotafold {

struct MotionGenerationOptions {
    double meanGapTolerance = 0.25;  // every frame's mean gap at most this [mm]
    double maxGapTolerance = 1.0;    // and its largest gap [mm]
    int maxKeyFrames = 8;            // flat and final included
    // Keep only the first and the last key frame of the project as the starting point.
    bool fromFlatAndFinal = true;
    // Optimise the final key frame's shape too, e.g. to clear collisions: a global phase
    // (finalGlobalSamples start shapes over torsion levels and slopes, fold slopes and levels)
    // then local searches from the best finalLocalStarts of them, its mean fold within
    // finalMeanFoldTolerance of the design's.
    bool optimiseFinal = true;
    int finalGlobalSamples = 48;
    int finalLocalStarts = 2;
    double finalMeanFoldTolerance = 3.0 * 3.14159265358979323846 / 180.0;  // [rad]
    // When the final state's seam stays open (its mean gap above half the tolerance or its
    // largest above 0.8 of it) with the design's control values, the search raises their number
    // by two at a time up to this (every key frame is resampled; 0 or the design's own count:
    // never).
    int maxControlValues = 9;
    // When the final state does not close near the design's fold, the mean folds at which the
    // design's seam closes are looked for over the fold bounds (findSeamClosures, with the
    // tolerances and the thread count from these options). With finalFoldMayMove the final key is
    // folded to the nearest such level that closes without its segments passing through each other
    // (corpus design 3: asked 132°, closes at 64°), and the result says so. Off: the design's fold
    // is kept and the result says where it would close.
    bool finalFoldMayMove = true;
    SeamClosureOptions seamClosure;
    // When the final state's own search does not close, a global search over the whole box of
    // fold and torsion values (searchClosedState, final_state_search.h) looks for a closed state
    // with its mean fold in the band (the design's ± finalMeanFoldTolerance) before the fold is
    // moved, and, when the fold may move and no closing level closes, over the whole range of
    // folds (from seamClosure.lowestLevel) before the design is said not to close. The band, the
    // preferred fold, the tolerances, the path check and the thread count are the generator's.
    ClosedStateSearchOptions closedStateSearch;
    // The final shape must keep the frames interpolated from the key before it valid (and the
    // flat key's limit rulings, which it sets). Off: that is asked only when the unconstrained
    // final state does not close within the tolerances (a final state that closes leaves the
    // keys in between to repair the path; one that does not fails cleanly with a valid path).
    bool finalKeepsPathValid = false;
    // Each added key frame's search: start shapes around its interpolation (its mean fold held)
    // and local searches from the best of them, side by side on the cores. Off by default: with
    // 8 samples and 2 starts the design corpus met the defaults in 8 designs instead of 9 and
    // took 1.7 times the work (docs/dev/TESTING.md).
    int keyGlobalSamples = 0;
    int keyLocalStarts = 1;
    // Threads for the shape searches' starts and the motion evaluations (0: one per core); the
    // generated motion is the same for every count.
    int threads = 0;
    // Penetrations shallower than this count as contact, not collision [mm]: the model's
    // surfaces have no thickness, and where layers are folded flat onto each other (the closed
    // fins) or two segments meet at a seam with a small gap they touch. Unset: the project's
    // paper thickness (MotionSettings::paperThickness, 0.1 mm: 80 g/m² office paper).
    std::optional<double> contactTolerance;
    // Each key's search (its collision contact tolerance and gap sampling are set from the
    // above and the project). The least-squares stage brings each search near its optimum, so
    // 1000 simplex evaluations per local search suffice: on the bundled designs 3000 met the
    // tolerances too and took 2.4–2.7 times as long (docs/dev/TESTING.md).
    ShapeOptimizerOptions shape = [] {
        ShapeOptimizerOptions options;
        options.maxEvaluations = 1000;
        options.maxSeconds = 600.0;  // the evaluations bound the work: reproducible on any machine
        return options;
    }();
    // The gap the tolerances judge and the key frames' searches close: the paper's metric (each
    // boundary sample to the nearest point of the neighbour's boundary) or the material gap
    // (the same point of paper seen from both segments; never smaller). Interpolated frames
    // are posed by the paper's metric either way, as the evaluation poses them.
    GapDefinition gap = GapDefinition::PointToPolyline;
    // The search runs at the editing sampling; every candidate key's rulings and collisions and
    // every frame of the motion are checked at the export sampling (when true) or at the
    // editing sampling (faster, coarser).
    bool verifyAtExportSampling = true;
    // Called with the work done so far out of `total` (a key's shape search is one part; the
    // exchanges at the key-frame limit may hold it near the end for a while).
    std::function<void(int done, int total)> progress;

    void validate() const;  // throws InvalidInputError
};

struct MotionGenerationStep {
    int frame = 0;           // the frame made a key frame
    double gapBefore = 0.0;  // its mean gap before / after [mm]
    double gapAfter = 0.0;
    std::string why;  // "gap", "max gap", "rulings", "collisions"
};

enum class MotionGenerationStop : unsigned char {
    WithinTolerance,  // every frame meets the tolerances, valid and collision free
    KeyFrameLimit,    // maxKeyFrames reached first
    NoProgress,       // the worst frame could not be improved
    // The final state's seam stays open (a gap above 1.5 times its tolerance, or a broken
    // constraint) after every search, the closing levels' included: no key frame in between can
    // close the last frame, so none is spent (MotionGeneration::seamClosure says why).
    FinalStateOpen,
    Cancelled,
};
std::string toString(MotionGenerationStop stop);

// A frame of the result that misses the tolerances, and by how much.
struct MotionGenerationMiss {
    int frame = 0;
    std::string why;  // "gap", "max gap", "rulings", "collisions"
    double meanGap = 0.0, maxGap = 0.0, collisionDepth = 0.0;  // [mm]
    int rulingCrossings = 0;
};

struct MotionGeneration {
    Project project;  // the generated motion
    // The final state's search: its one-line summary (gaps, the constraints it sits on, why it
    // stopped) and the fold/torsion control values the motion ended with.
    std::string finalSearch;
    int controlValues = 0;
    // Where the design's seam closes, when the final state did not close near its fold (one
    // sentence, empty when not looked for), and whether the final key was folded there.
    std::string seamClosure;
    bool finalFoldMoved = false;
    double askedFinalMeanFold = 0.0, finalMeanFold = 0.0;  // [rad], the final key's mean fold
    std::vector<MotionGenerationMiss> misses;              // every frame that misses, worst first
    std::vector<MotionGenerationStep> steps;
    std::vector<int> removedKeyFrames;  // frames whose key frames were found unnecessary
    // Over every frame of the result, at the search sampling, of the judged gap (`gap`).
    GapDefinition gap = GapDefinition::PointToPolyline;
    double worstMeanGap = 0.0, worstMaxGap = 0.0;
    int worstMeanGapFrame = 0;
    int invalidFrames = 0, collidingFrames = 0;
    double seconds = 0.0;
    MotionGenerationStop stop = MotionGenerationStop::WithinTolerance;
    std::string summary() const;
};

// Throws InvalidInputError for a project without two key frames or bad options, CancelledError
// is never thrown: a cancelled run returns what it reached (stop = Cancelled).
MotionGeneration generateMotion(const Project& project, const MotionGenerationOptions& options,
                                const std::atomic<bool>* cancel = nullptr,
                                const std::function<void(const std::string& stage)>& report = {});

}  // namespace rotafold
