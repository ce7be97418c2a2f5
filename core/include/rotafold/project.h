#pragma once
// A Rotafold project: the crease pattern, the samplings and the key frames of the motion.

#include <optional>
#include <string>
#include <vector>

#include "rotafold/crease_pattern.h"
#include "rotafold/fold_parameters.h"
#include "rotafold/sampling.h"
#include "rotafold/segment_pose.h"

namespace rotafold {

struct KeyFrame {
    std::string name;
    double time = 0.0;  // position in the motion, 0 = flat … 1 = final
    FoldParameters fold;
    SegmentPose pose;

    bool operator==(const KeyFrame&) const = default;
};

struct Project {
    std::string title;
    CreasePatternSpec pattern;
    Sampling editSampling;                                 // while editing (interactive)
    Sampling exportSampling = rotafold::exportSampling();  // evaluation and export
    std::vector<KeyFrame> keyFrames;

    bool operator==(const Project&) const = default;

    // Throws InvalidInputError naming the offending part (pattern, sampling, key frame).
    void validate() const;
    // The flat-limit direction of key frame `index` (math.md §2.3): the next key frame's fold
    // (or the previous one's) when this one is flat, nothing otherwise.
    std::optional<FoldParameters> flatLimitDirection(int index) const;
};

}  // namespace rotafold
