#pragma once
// A Rotafold project: the crease pattern, the samplings and the motion (its key frames).

#include <optional>
#include <string>
#include <vector>

#include "rotafold/crease_pattern.h"
#include "rotafold/fold_parameters.h"
#include "rotafold/sampling.h"
#include "rotafold/segment_pose.h"

namespace rotafold {

// How fold angle, torsion and pose change between key frames (MATH.md §6).
enum class Interpolation {
    Linear,         // the paper's; always valid between valid keys in the bundled motions
    MonotoneCubic,  // PCHIP in time, C¹ at keys; falls back to linear on an interval with an
                    // invalid frame (§6.4: per-parameter cubics can make rulings cross)
};

// Upper bound of a motion's length; also bounds what a file can make us allocate.
inline constexpr int kMaxFrameCount = 100000;
// Thickest sheet a project may declare [mm] (card is ~0.3 mm, board a few mm).
inline constexpr double kMaxPaperThickness = 10.0;

struct MotionSettings {
    int frameCount = 41;  // frames 0 … frameCount − 1; frame 0 is t = 0, the last t = 1
    Interpolation interpolation = Interpolation::Linear;
    // Re-optimise the pose of every interpolated frame (§6.2, recommended); key frames keep the
    // pose stored with them.
    bool optimisePoseEveryFrame = true;
    // The sheet's thickness [mm]. The model's surfaces have none, and where two segments meet
    // their faces pierce each other as deep as the seam's small gap; faces crossing by less than
    // this count as touching, not colliding, in every check (GUI, evaluate, Generate Motion).
    double paperThickness = 0.1;

    bool operator==(const MotionSettings&) const = default;
};

struct KeyFrame {
    std::string name;
    int frame = 0;  // position in the motion, 0 … frameCount − 1
    FoldParameters fold;
    SegmentPose pose;
    // Set when the key frame is designed by its rulings (MATH.md §1.9): the ruling angles the
    // user chose, and `fold` is derived from them (fitFoldToRulings). Edits keep this form; the
    // motion interpolates `fold` like any other key frame's.
    std::optional<RulingParameters> rulings;

    bool operator==(const KeyFrame&) const = default;
};

struct Project {
    std::string title;
    CreasePatternSpec pattern;
    Sampling editSampling = rotafold::editingSampling();   // while editing (interactive)
    Sampling exportSampling = rotafold::exportSampling();  // evaluation and export
    MotionSettings motion;
    // Ruling control points of the designs by rulings; 0 means the default, 2M − 1 for M fold
    // control values (at the fold's control points and halfway between: with only M a fold
    // with a local extremum is not determined by its rulings, MATH.md §1.9).
    int rulingControlPoints = 0;
    std::vector<KeyFrame> keyFrames;  // by increasing frame

    bool operator==(const Project&) const = default;

    // Throws InvalidInputError naming the offending part (pattern, sampling, motion, key frame).
    void validate() const;
    // The motion and key-frame part of validate(), without the (costlier) pattern check.
    void validateMotion() const;
    // The flat-limit direction of key frame `index` (MATH.md §2.3): the linear path tangent, i.e.
    // the next key frame's fold (or the previous one's) when this one is flat, nothing otherwise.
    std::optional<FoldParameters> flatLimitDirection(int index) const;

    // The number of ruling control points in use: the setting, or its default.
    int rulingControlCount() const;

    // t = frame / (frameCount − 1), 0 for a one-frame motion.
    double frameTime(int frame) const;
    // The index of the key frame at `frame`, or −1 when the frame is interpolated.
    int keyFrameAt(int frame) const;
    // The index where a key frame at `frame` belongs to keep the list ordered.
    int keyFrameInsertionIndex(int frame) const;
};

// The flat sheet as a motion's first key frame: "flat" at frame 0, `controlValues` zero fold
// angles and torsions, the identity pose.
KeyFrame flatKeyFrame(std::size_t controlValues);

// Name of an interpolation mode in files and on the command line ("linear", "monotone-cubic").
const char* interpolationName(Interpolation interpolation);
// Throws InvalidInputError listing the accepted names.
Interpolation interpolationFromName(const std::string& name);

}  // namespace rotafold
