#pragma once
// The folding motion: the frames between key frames (MATH.md §6) and their evaluation.
//
// A frame's fold angle and torsion are interpolated per control point between the bracketing
// key frames, its pose by quaternion slerp between the keys' gauge-fixed poses (§6.2); frames
// before the first or after the last key hold that key. With "optimise pose in every frame" the
// interpolated pose is only the start of a pose optimisation (§5.5).

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "rotafold/collision.h"
#include "rotafold/evaluation.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project.h"

namespace rotafold {

// One frame of the motion before it is built: what the interpolation gives.
struct FrameState {
    FoldParameters fold;
    std::optional<FoldParameters> flatLimitDirection;  // flat keys only (§2.3)
    SegmentPose pose;      // the key's (gauge-fixed) pose or the interpolated one
    int keyIndex = -1;     // the key frame at this frame, −1 for an interpolated frame
    int previousKey = -1;  // the bracketing key frames; equal at a key and outside the keys' range
    int nextKey = -1;
    Interpolation interpolation = Interpolation::Linear;  // what produced this state

    bool interpolated() const { return previousKey != nextKey; }
    bool operator==(const FrameState&) const = default;
};

// Interpolates the key frames of a project. The key poses are given separately because they are
// interpolated with their gauge fixed (§6.2), which needs the keys' shapes.
class MotionInterpolator {
public:
    // `keyPoses[k]` is the pose of key frame k to interpolate (usually gauge-fixed).
    MotionInterpolator(const Project& project, std::vector<SegmentPose> keyPoses);

    int frameCount() const { return m_frameCount; }
    // Throws InvalidInputError for a frame outside 0 … frameCount − 1.
    FrameState frame(int frame, Interpolation mode) const;
    // False when the keys' rotations relative to the first key reach 170°, where the rotation
    // vectors of the cubic pose interpolation stop being unique; slerp is used instead.
    bool cubicRotationUsable() const { return m_cubicRotation; }

private:
    struct Series {  // one interpolated scalar over the key frames, with its PCHIP slopes
        std::vector<double> values, slopes;
    };
    double cubicValue(const Series& series, int interval, double u) const;

    int m_frameCount = 1;
    std::vector<double> m_keyFrames;  // positions of the keys
    std::vector<FoldParameters> m_folds;
    std::vector<std::optional<FoldParameters>> m_flatDirections;
    std::vector<SegmentPose> m_poses;
    std::vector<Series> m_foldSeries, m_torsionSeries;  // per control point
    std::vector<Series> m_translationSeries;            // x, y, z
    std::vector<Series> m_rotationSeries;               // rotation vector relative to the first key
    bool m_cubicRotation = true;
};

// Pose optimiser options whose result does not depend on the machine's speed.
inline PoseOptimizerOptions reproduciblePoseOptions() {
    PoseOptimizerOptions options;
    options.maxSeconds = 600.0;
    return options;
}

struct MotionEvaluationOptions {
    Sampling sampling;
    // Re-optimise the pose of interpolated frames (the project's setting by default).
    std::optional<bool> optimisePose;
    // gapSamples is taken from the sampling. The wall-clock limit is only a safety net here (the
    // iteration limits bound the work): a frame must come out the same on a slow machine, under
    // a sanitizer or with other work running, so that evaluations are reproducible.
    PoseOptimizerOptions pose = reproduciblePoseOptions();
    bool measureCollisions = true;
    CollisionOptions collisions;  // its contactTolerance is replaced by the one below
    // Faces crossing by less than this touch, not collide [mm]; the project's paper thickness
    // (MotionSettings::paperThickness) when unset.
    std::optional<double> contactTolerance;
    int threads = 0;  // 0: one per core
    // Evaluate only these frames (the others keep their previous results); all when empty.
    std::vector<int> onlyFrames;
    // A builder the caller has already made for this project's pattern at `sampling`: copied
    // instead of building the pattern's flat crease again (a fifth of a one-frame evaluation at
    // n = 161). Ignored when it was built for another pattern or sampling.
    const SegmentBuilder* builder = nullptr;

    void validate() const;  // throws InvalidInputError naming the bad option
};

// An evaluated frame.
struct FrameResult {
    FrameState state;
    SegmentPose pose;                                  // what the frame is shown and measured with
    std::optional<PoseOptimization> poseOptimization;  // when its pose was re-optimised
    FrameEvaluation evaluation;
    bool cubicRejected = false;  // monotone cubic was asked for, its interval fell back to linear

    // Rulings valid (no crossing, no focal violation, feasible fold).
    bool valid() const { return evaluation.metrics.valid(); }
};

struct MotionEvaluationReport {
    bool cancelled = false;
    int framesRecomputed = 0;  // fully evaluated in this call (the others were up to date)
    int framesChecked = 0;     // monotone-cubic frames built to check their validity
    int frameCount = 0;
    int rejectedIntervals = 0;  // monotone-cubic intervals that fell back to linear
    double seconds = 0.0;
};

// Evaluates every frame and keeps the results. A later call recomputes only frames whose inputs
// changed (an edit of one key frame touches the frames up to its neighbouring keys), so it is
// cheap to call after every edit. Not thread-safe itself; it runs its own worker threads.
class MotionEvaluator {
public:
    // Called from worker threads with the number of frames finished so far and the total.
    using Progress = std::function<void(int done, int total)>;

    MotionEvaluator();
    ~MotionEvaluator();
    MotionEvaluator(const MotionEvaluator&) = delete;
    MotionEvaluator& operator=(const MotionEvaluator&) = delete;

    // Throws InvalidInputError / GeometryError for an unusable project or options (and keeps the
    // previous results). When `cancel` becomes true the frames finished so far are kept and the
    // others are recomputed by the next call.
    MotionEvaluationReport evaluate(const Project& project, const MotionEvaluationOptions& options,
                                    const std::atomic<bool>* cancel = nullptr,
                                    const Progress& progress = {});

    // One per frame of the last evaluated project; check upToDate() after a cancelled call.
    const std::vector<FrameResult>& frames() const { return m_frames; }
    bool upToDate(int frame) const;
    bool complete() const;
    void clear();

private:
    struct Context;
    struct KeyGauge;
    std::vector<SegmentPose> keyPoses(const Project& project, const SegmentBuilder& builder);

    std::unique_ptr<Context> m_context;  // what every cached result depends on
    std::vector<KeyGauge> m_keyGauges;
    std::vector<FrameResult> m_frames;
    std::vector<char> m_upToDate;
    std::vector<std::optional<std::pair<FrameState, bool>>> m_cubicVerdicts;  // state, valid
};

// Frame `frame` made a key frame: its interpolated shape and its evaluated pose (re-optimised when
// the project says so), named "frame K". Throws InvalidInputError when it is a key already.
KeyFrame keyFrameFromFrame(const Project& project, int frame, const Sampling& sampling);

// Key frames that only pin the pose (the paper's Fig. 8 squares): their fold angle and torsion
// are what the motion would interpolate there without them (within 1e-9 rad and 1e-12 /mm).
// The first and last key frame always count as shape key frames.
std::vector<bool> poseOnlyKeyFrames(const Project& project);

// The pose optimised for each key frame at `sampling`, started from its stored pose (reproducible
// options, the sampling's gap samples), on every core. `cancel` stops handing out key frames;
// `progress` (called from worker threads) reports finished key frames. One entry per key frame,
// empty for the key frames a cancel left out.
std::vector<std::optional<PoseOptimization>> optimiseKeyFramePoses(
    const Project& project, const Sampling& sampling, const std::atomic<bool>* cancel = nullptr,
    const std::function<void(int done, int total)>& progress = {});

}  // namespace rotafold
