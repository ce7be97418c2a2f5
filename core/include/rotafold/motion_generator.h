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
#include <string>
#include <vector>

#include "rotafold/project.h"
#include "rotafold/shape_optimizer.h"

namespace rotafold {

struct MotionGenerationOptions {
    double meanGapTolerance = 0.25;  // every frame's mean gap at most this [mm]
    double maxGapTolerance = 1.0;    // and its largest gap [mm]
    int maxKeyFrames = 8;            // flat and final included
    // Keep only the first and the last key frame of the project as the starting point.
    bool fromFlatAndFinal = true;
    // Optimise the final key frame's shape too (its mean fold held), e.g. to clear collisions.
    bool optimiseFinal = true;
    // Penetrations shallower than this count as contact, not collision [mm]: the model's
    // surfaces have no thickness, and where layers are folded flat onto each other (the closed
    // fins) they touch; real paper is about this thick (80 g/m² office paper: 0.1 mm).
    double contactTolerance = 0.1;
    // Each key's search (its collision contact tolerance and gap sampling are set from the
    // above and the project); more evaluations than for one frame by default: a key serves the
    // frames on both sides of it.
    ShapeOptimizerOptions shape = [] {
        ShapeOptimizerOptions options;
        options.maxEvaluations = 3000;
        options.maxSeconds = 600.0;  // the evaluations bound the work: reproducible on any machine
        return options;
    }();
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
    Cancelled,
};
std::string toString(MotionGenerationStop stop);

struct MotionGeneration {
    Project project;  // the generated motion
    std::vector<MotionGenerationStep> steps;
    std::vector<int> removedKeyFrames;  // frames whose key frames were found unnecessary
    // Over every frame of the result, at the search sampling.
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
