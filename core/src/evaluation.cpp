#include "rotafold/evaluation.h"

#include "rotafold/error.h"

namespace rotafold {

SegmentBuilder makeBuilder(const Project& project, const Sampling& sampling) {
    sampling.validate();
    return SegmentBuilder(CreasePattern(project.pattern, sampling.curveSegments), sampling);
}

SegmentShape buildKeyFrame(const SegmentBuilder& builder, const Project& project, int index) {
    if (index < 0 || index >= static_cast<int>(project.keyFrames.size())) {
        throw InvalidInputError("there is no key frame " + std::to_string(index) +
                                " (the project has " + std::to_string(project.keyFrames.size()) +
                                ")");
    }
    BuildOptions options;
    options.flatLimitDirection = project.flatLimitDirection(index);
    return builder.build(project.keyFrames[index].fold, options);
}

FrameEvaluation evaluateKeyFrame(const SegmentBuilder& builder, const Project& project, int index,
                                 const CollisionOptions& collisionOptions) {
    FrameEvaluation evaluation;
    evaluation.shape = buildKeyFrame(builder, project, index);
    evaluation.metrics = measureSegment(evaluation.shape);
    const SegmentPose& pose = project.keyFrames[index].pose;
    const int segments = project.pattern.segmentCount;
    const int samples = builder.sampling().gapSamples;
    evaluation.gap = measureGap(evaluation.shape, pose, segments, samples);
    evaluation.materialGap =
        measureGap(evaluation.shape, pose, segments, samples, GapDefinition::Material);
    evaluation.collisions = findCollisions(evaluation.shape, pose, segments, collisionOptions);
    return evaluation;
}

}  // namespace rotafold
