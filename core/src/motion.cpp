#include "rotafold/motion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>

#include "rotafold/error.h"
#include "rotafold/parallel.h"
#include "rotafold/pchip.h"

namespace rotafold {

namespace {

// Relative rotations beyond this make rotation vectors ambiguous near π (§6.4).
constexpr double kCubicRotationLimit = 170.0 * std::numbers::pi / 180.0;

Eigen::Vector3d rotationVector(const Eigen::Quaterniond& q) {
    const Eigen::AngleAxisd angleAxis(q.w() < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q);
    return angleAxis.angle() * angleAxis.axis();
}

Eigen::Quaterniond fromRotationVector(const Eigen::Vector3d& r) {
    const double angle = r.norm();
    if (angle < 1e-300) {
        return Eigen::Quaterniond::Identity();
    }
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Interpolation

MotionInterpolator::MotionInterpolator(const Project& project, std::vector<SegmentPose> keyPoses)
    : m_frameCount(project.motion.frameCount), m_poses(std::move(keyPoses)) {
    const auto keys = static_cast<int>(project.keyFrames.size());
    ROTAFOLD_ASSERT(keys > 0 && static_cast<int>(m_poses.size()) == keys,
                    "one pose per key frame is needed");
    for (int k = 0; k < keys; ++k) {
        m_keyFrames.push_back(project.keyFrames[k].frame);
        m_folds.push_back(project.keyFrames[k].fold);
        m_flatDirections.push_back(project.flatLimitDirection(k));
    }
    auto series = [&](auto valueOf) {
        Series s;
        for (int k = 0; k < keys; ++k) {
            s.values.push_back(valueOf(k));
        }
        s.slopes = pchipSlopes(m_keyFrames, s.values);
        return s;
    };
    for (std::size_t j = 0; j < m_folds[0].foldAngle.size(); ++j) {
        m_foldSeries.push_back(series([&](int k) { return m_folds[k].foldAngle[j]; }));
    }
    for (std::size_t j = 0; j < m_folds[0].torsion.size(); ++j) {
        m_torsionSeries.push_back(series([&](int k) { return m_folds[k].torsion[j]; }));
    }
    for (int axis = 0; axis < 3; ++axis) {
        m_translationSeries.push_back(series([&](int k) { return m_poses[k].translation[axis]; }));
    }
    // Rotation vectors relative to the first key: a C¹ rotation path when the keys' rotations
    // stay well inside π of it (the prototype's scheme, §6.4).
    std::vector<Eigen::Vector3d> vectors;
    for (int k = 0; k < keys; ++k) {
        vectors.push_back(rotationVector(m_poses[0].rotation.conjugate() * m_poses[k].rotation));
        m_cubicRotation = m_cubicRotation && vectors.back().norm() < kCubicRotationLimit;
    }
    for (int axis = 0; axis < 3; ++axis) {
        m_rotationSeries.push_back(series([&](int k) { return vectors[k][axis]; }));
    }
}

double MotionInterpolator::cubicValue(const Series& series, int interval, double u) const {
    const double h = m_keyFrames[interval + 1] - m_keyFrames[interval];
    return hermite(series.values[interval], series.values[interval + 1], series.slopes[interval],
                   series.slopes[interval + 1], h, u);
}

FrameState MotionInterpolator::frame(int frame, Interpolation mode) const {
    if (frame < 0 || frame >= m_frameCount) {
        throw InvalidInputError("there is no frame " + std::to_string(frame) +
                                " (the motion has frames 0 to " + std::to_string(m_frameCount - 1) +
                                ")");
    }
    const auto keys = static_cast<int>(m_keyFrames.size());
    FrameState state;
    state.interpolation = mode;
    const auto at = static_cast<double>(frame);
    // Find the interval [k, k + 1] holding the frame; hold the end keys outside their range.
    int k = static_cast<int>(std::upper_bound(m_keyFrames.begin(), m_keyFrames.end(), at) -
                             m_keyFrames.begin()) -
            1;
    if (k < 0 || k == keys - 1 || m_keyFrames[k] == at) {
        const int held = std::clamp(k, 0, keys - 1);
        state.fold = m_folds[held];
        state.pose = m_poses[held];
        state.previousKey = state.nextKey = held;
        if (m_keyFrames[held] == at) {
            state.keyIndex = held;
            state.flatLimitDirection = m_flatDirections[held];
        }
        return state;
    }
    state.previousKey = k;
    state.nextKey = k + 1;
    const double u = (at - m_keyFrames[k]) / (m_keyFrames[k + 1] - m_keyFrames[k]);
    const FoldParameters& from = m_folds[k];
    const FoldParameters& to = m_folds[k + 1];
    state.fold = from;
    const bool cubic = mode == Interpolation::MonotoneCubic;
    for (std::size_t j = 0; j < from.foldAngle.size(); ++j) {
        state.fold.foldAngle[j] = cubic ? cubicValue(m_foldSeries[j], k, u)
                                        : (1.0 - u) * from.foldAngle[j] + u * to.foldAngle[j];
    }
    for (std::size_t j = 0; j < from.torsion.size(); ++j) {
        state.fold.torsion[j] = cubic ? cubicValue(m_torsionSeries[j], k, u)
                                      : (1.0 - u) * from.torsion[j] + u * to.torsion[j];
    }
    if (cubic) {
        for (int axis = 0; axis < 3; ++axis) {
            state.pose.translation[axis] = cubicValue(m_translationSeries[axis], k, u);
        }
    } else {
        state.pose.translation =
            (1.0 - u) * m_poses[k].translation + u * m_poses[k + 1].translation;
    }
    if (cubic && m_cubicRotation) {
        const Eigen::Vector3d r(cubicValue(m_rotationSeries[0], k, u),
                                cubicValue(m_rotationSeries[1], k, u),
                                cubicValue(m_rotationSeries[2], k, u));
        state.pose.rotation = (m_poses[0].rotation * fromRotationVector(r)).normalized();
    } else {
        state.pose.rotation = slerpShortest(m_poses[k].rotation, m_poses[k + 1].rotation, u);
    }
    return state;
}

// ---------------------------------------------------------------------------------------------
// Evaluation

void MotionEvaluationOptions::validate() const {
    sampling.validate();
    pose.validate();
    collisions.validate();
    if (contactTolerance && !(*contactTolerance >= 0.0 && std::isfinite(*contactTolerance))) {
        throw InvalidInputError("the contact tolerance must be a length of 0 mm or more (got " +
                                formatNumber(*contactTolerance) + ")");
    }
    for (int frame : onlyFrames) {
        if (frame < 0 || frame > kMaxFrameCount) {
            throw InvalidInputError("there is no frame " + std::to_string(frame) + " to evaluate");
        }
    }
    if (threads < 0 || threads > 1024) {
        throw InvalidInputError("the number of threads must be 0 (one per core) to 1024 (got " +
                                std::to_string(threads) + ")");
    }
}

struct MotionEvaluator::Context {
    CreasePatternSpec pattern;
    Sampling sampling;
    bool optimisePose = true;
    bool measureCollisions = true;
    double contactTolerance = 0.0, touchTolerance = 0.0;
    PoseOptimizerOptions pose;
    std::unique_ptr<SegmentBuilder> builder;

    bool sameInputs(const Context& other) const {
        const PoseOptimizerOptions& a = pose;
        const PoseOptimizerOptions& b = other.pose;
        return pattern == other.pattern && sampling == other.sampling &&
               optimisePose == other.optimisePose && measureCollisions == other.measureCollisions &&
               contactTolerance == other.contactTolerance &&
               touchTolerance == other.touchTolerance && a.gapSamples == b.gapSamples &&
               a.definition == b.definition && a.constraint == b.constraint &&
               a.tryAllStarts == b.tryAllStarts && a.polishMean == b.polishMean &&
               a.maxIterations == b.maxIterations && a.maxSeconds == b.maxSeconds &&
               a.stepTolerance == b.stepTolerance && a.gapTolerance == b.gapTolerance &&
               a.screwAngleGate == b.screwAngleGate;
    }
};

struct MotionEvaluator::KeyGauge {
    FoldParameters fold;
    std::optional<FoldParameters> direction;
    SegmentPose stored, fixed;
};

MotionEvaluator::MotionEvaluator() = default;
MotionEvaluator::~MotionEvaluator() = default;

bool MotionEvaluator::upToDate(int frame) const {
    return frame >= 0 && frame < static_cast<int>(m_upToDate.size()) && m_upToDate[frame] != 0;
}

bool MotionEvaluator::complete() const {
    return !m_upToDate.empty() &&
           std::all_of(m_upToDate.begin(), m_upToDate.end(), [](char c) { return c != 0; });
}

void MotionEvaluator::clear() {
    m_context.reset();
    m_keyGauges.clear();
    m_frames.clear();
    m_upToDate.clear();
    m_cubicVerdicts.clear();
}

std::vector<SegmentPose> MotionEvaluator::keyPoses(const Project& project,
                                                   const SegmentBuilder& builder) {
    // Key poses are interpolated with their gauge fixed (§6.2), which needs each key's shape;
    // keys that did not change reuse the previous gauge.
    std::vector<KeyGauge> gauges;
    std::vector<SegmentPose> poses;
    SegmentShape shape;
    for (int k = 0; k < static_cast<int>(project.keyFrames.size()); ++k) {
        const KeyFrame& key = project.keyFrames[k];
        KeyGauge gauge{key.fold, project.flatLimitDirection(k), key.pose, key.pose};
        const auto cached =
            std::find_if(m_keyGauges.begin(), m_keyGauges.end(), [&](const auto& g) {
                return g.fold == gauge.fold && g.direction == gauge.direction &&
                       g.stored == key.pose;
            });
        if (cached != m_keyGauges.end()) {
            gauge.fixed = cached->fixed;
        } else {
            BuildOptions options;
            options.flatLimitDirection = gauge.direction;
            builder.build(key.fold, options, shape);
            gauge.fixed = fixGauge(key.pose, shape, builder.pattern());
        }
        poses.push_back(gauge.fixed);
        gauges.push_back(std::move(gauge));
    }
    m_keyGauges = std::move(gauges);
    return poses;
}

MotionEvaluationReport MotionEvaluator::evaluate(const Project& project,
                                                 const MotionEvaluationOptions& options,
                                                 const std::atomic<bool>* cancel,
                                                 const Progress& progress) {
    const auto started = std::chrono::steady_clock::now();
    project.validate();
    options.validate();
    auto context = std::make_unique<Context>();
    context->pattern = project.pattern;
    context->sampling = options.sampling;
    context->optimisePose = options.optimisePose.value_or(project.motion.optimisePoseEveryFrame);
    context->measureCollisions = options.measureCollisions;
    context->contactTolerance = options.contactTolerance.value_or(project.motion.paperThickness);
    context->touchTolerance = options.collisions.touchTolerance;
    context->pose = options.pose;
    context->pose.gapSamples = options.sampling.gapSamples;
    if (!m_context || !m_context->sameInputs(*context)) {
        // Built before anything is dropped: an unusable pattern keeps the previous results.
        const bool reusable =
            options.builder && options.builder->builtFor(project.pattern, options.sampling);
        context->builder =
            reusable ? std::make_unique<SegmentBuilder>(*options.builder)
                     : std::make_unique<SegmentBuilder>(makeBuilder(project, options.sampling));
        clear();
        m_context = std::move(context);
    }
    const SegmentBuilder& builder = *m_context->builder;
    const MotionInterpolator interpolator(project, keyPoses(project, builder));

    const int frameCount = project.motion.frameCount;
    m_frames.resize(frameCount);
    m_upToDate.resize(frameCount, 0);
    m_cubicVerdicts.resize(frameCount);
    const Interpolation mode = project.motion.interpolation;
    std::vector<FrameState> states(frameCount);
    for (int f = 0; f < frameCount; ++f) {
        states[f] = interpolator.frame(f, mode);
    }
    // The frames asked for; with monotone cubic also the rest of their intervals, whose validity
    // decides whether the interval stays cubic.
    std::vector<char> wanted(frameCount, options.onlyFrames.empty() ? 1 : 0);
    std::vector<char> inWantedInterval = wanted;
    for (int f : options.onlyFrames) {
        if (f >= frameCount) {
            throw InvalidInputError("there is no frame " + std::to_string(f) + " (the motion has " +
                                    std::to_string(frameCount) + " frames)");
        }
        wanted[f] = 1;
        for (int g = 0; g < frameCount; ++g) {
            inWantedInterval[g] =
                inWantedInterval[g] || (states[g].interpolated() && states[f].interpolated() &&
                                        states[g].previousKey == states[f].previousKey);
        }
    }
    const int threads = threadCount(options.threads);
    MotionEvaluationReport report;
    report.frameCount = frameCount;
    std::atomic<int> done{0};
    int total = 0;
    auto reportProgress = [&] {
        const int finished = done.fetch_add(1) + 1;
        if (progress) {
            progress(finished, total);
        }
    };

    // Monotone cubic: build every in-between frame and check its rulings; an interval with one
    // invalid frame falls back to linear (§6.4). Verdicts are kept per frame state.
    std::vector<char> rejected(frameCount, 0);
    if (mode == Interpolation::MonotoneCubic) {
        std::vector<int> unchecked;
        for (int f = 0; f < frameCount; ++f) {
            const auto& verdict = m_cubicVerdicts[f];
            if (inWantedInterval[f] && states[f].interpolated() &&
                !(verdict && verdict->first == states[f])) {
                unchecked.push_back(f);
            }
        }
        total = static_cast<int>(unchecked.size()) + frameCount;
        std::vector<SegmentShape> scratch(threads);
        const bool finished =
            parallelFor(static_cast<int>(unchecked.size()), threads, cancel, [&](int job, int w) {
                const int f = unchecked[job];
                BuildOptions buildOptions;
                buildOptions.flatLimitDirection = states[f].flatLimitDirection;
                buildOptions.rulingsOnly = true;
                builder.build(states[f].fold, buildOptions, scratch[w]);
                m_cubicVerdicts[f] = std::make_pair(states[f], measureRulings(scratch[w]).valid());
                reportProgress();
            });
        report.framesChecked = static_cast<int>(unchecked.size());
        if (!finished) {
            report.cancelled = true;
            report.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            return report;
        }
        for (int f = 0; f < frameCount;) {
            if (!states[f].interpolated()) {
                ++f;
                continue;
            }
            int end = f;
            bool valid = true, checked = true;
            while (end < frameCount && states[end].interpolated() &&
                   states[end].previousKey == states[f].previousKey) {
                checked = checked && inWantedInterval[end];
                valid = valid && (!inWantedInterval[end] || m_cubicVerdicts[end]->second);
                ++end;
            }
            if (checked && !valid) {
                ++report.rejectedIntervals;
                for (int g = f; g < end; ++g) {
                    states[g] = interpolator.frame(g, Interpolation::Linear);
                    rejected[g] = 1;
                }
            }
            f = end;
        }
    }

    std::vector<int> pending;
    for (int f = 0; f < frameCount; ++f) {
        const bool stale = !m_upToDate[f] || !(m_frames[f].state == states[f]) ||
                           m_frames[f].cubicRejected != (rejected[f] != 0);
        if (stale && wanted[f]) {
            pending.push_back(f);
        } else if (stale) {
            m_upToDate[f] = 0;  // left out of this call: no longer matches the project
        }
    }
    total = done.load() + static_cast<int>(pending.size());
    const int segments = project.pattern.segmentCount;
    const int gapSamples = options.sampling.gapSamples;
    CollisionOptions collisionOptions = options.collisions;
    collisionOptions.contactTolerance = m_context->contactTolerance;
    std::vector<PoseOptimizer> optimizers;
    for (int w = 0; w < threads; ++w) {
        optimizers.emplace_back(m_context->pose);
    }
    const bool finished =
        parallelFor(static_cast<int>(pending.size()), threads, cancel, [&](int job, int w) {
            const int f = pending[job];
            m_upToDate[f] = 0;
            FrameResult& result = m_frames[f];
            const FrameState& state = states[f];
            FrameEvaluation& evaluation = result.evaluation;
            BuildOptions buildOptions;
            buildOptions.flatLimitDirection = state.flatLimitDirection;
            builder.build(state.fold, buildOptions, evaluation.shape);
            evaluation.metrics = measureSegment(evaluation.shape);
            result.pose = state.pose;
            result.poseOptimization.reset();
            if (m_context->optimisePose && state.interpolated()) {
                result.poseOptimization =
                    optimizers[w].optimize(evaluation.shape, builder.pattern(), state.pose);
                result.pose = result.poseOptimization->pose;
            }
            evaluation.gap = measureGap(evaluation.shape, result.pose, segments, gapSamples);
            evaluation.materialGap = measureGap(evaluation.shape, result.pose, segments, gapSamples,
                                                GapDefinition::Material);
            evaluation.collisions =
                m_context->measureCollisions
                    ? findCollisions(evaluation.shape, result.pose, segments, collisionOptions)
                    : CollisionReport{};
            result.state = state;
            result.cubicRejected = rejected[f] != 0;
            m_upToDate[f] = 1;
            reportProgress();
        });
    for (int f : pending) {
        report.framesRecomputed += m_upToDate[f] != 0;
    }
    report.cancelled = !finished;
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return report;
}

KeyFrame keyFrameFromFrame(const Project& project, int frame, const Sampling& sampling) {
    if (frame < 0 || frame >= project.motion.frameCount) {
        throw InvalidInputError("there is no frame " + std::to_string(frame) +
                                " (the motion has frames 0 to " +
                                std::to_string(project.motion.frameCount - 1) + ")");
    }
    if (project.keyFrameAt(frame) >= 0) {
        throw InvalidInputError("frame " + std::to_string(frame) + " is a key frame already");
    }
    MotionEvaluationOptions options;
    options.sampling = sampling;
    options.measureCollisions = false;
    options.onlyFrames = {frame};
    options.threads = 1;
    MotionEvaluator evaluator;
    evaluator.evaluate(project, options);
    const FrameResult& result = evaluator.frames()[frame];
    KeyFrame key;
    key.name = "frame " + std::to_string(frame);
    key.frame = frame;
    key.fold = result.state.fold;
    key.pose = result.pose;
    return key;
}

std::vector<bool> poseOnlyKeyFrames(const Project& project) {
    const int count = static_cast<int>(project.keyFrames.size());
    std::vector<bool> poseOnly(static_cast<std::size_t>(count), false);
    for (int k = 1; k + 1 < count; ++k) {
        // The motion without this key: what would it interpolate at the key's frame?
        Project without = project;
        without.keyFrames.erase(without.keyFrames.begin() + k);
        const MotionInterpolator interpolator(without,
                                              std::vector<SegmentPose>(without.keyFrames.size()));
        const FoldParameters expected =
            interpolator.frame(project.keyFrames[k].frame, project.motion.interpolation).fold;
        const FoldParameters& actual = project.keyFrames[k].fold;
        auto near = [](const std::vector<double>& a, const std::vector<double>& b, double tol) {
            if (a.size() != b.size()) {
                return false;
            }
            for (std::size_t j = 0; j < a.size(); ++j) {
                if (std::abs(a[j] - b[j]) > tol) {
                    return false;
                }
            }
            return true;
        };
        poseOnly[k] = near(actual.foldAngle, expected.foldAngle, 1e-9) &&
                      near(actual.torsion, expected.torsion, 1e-12);
    }
    return poseOnly;
}

std::vector<std::optional<PoseOptimization>> optimiseKeyFramePoses(
    const Project& project, const Sampling& sampling, const std::atomic<bool>* cancel,
    const std::function<void(int done, int total)>& progress) {
    project.validate();
    const SegmentBuilder builder = makeBuilder(project, sampling);
    const int count = static_cast<int>(project.keyFrames.size());
    std::vector<std::optional<PoseOptimization>> results(static_cast<std::size_t>(count));
    const int threads = std::max(1, std::min<int>(count, std::thread::hardware_concurrency()));
    PoseOptimizerOptions options = reproduciblePoseOptions();
    options.gapSamples = sampling.gapSamples;
    std::vector<PoseOptimizer> optimizers(static_cast<std::size_t>(threads),
                                          PoseOptimizer(options));
    std::atomic<int> done{0};
    parallelFor(count, threads, cancel, [&](int k, int worker) {
        const SegmentShape shape = buildKeyFrame(builder, project, k);
        results[k] =
            optimizers[worker].optimize(shape, builder.pattern(), project.keyFrames[k].pose);
        if (progress) {
            progress(done.fetch_add(1) + 1, count);
        }
    });
    return results;
}

}  // namespace rotafold
