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
    // Penetrations shallower than this count as contact, not collision (the paper's thickness
    // is larger) [mm].
    double contactTolerance = 1e-6;
    ShapeOptimizerOptions shape;
    // The sampling the search and the per-frame checks run at (the editing sampling by default)
    // and the one every inserted key's rulings are verified at (the export sampling).
    bool verifyAtExportSampling = true;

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
