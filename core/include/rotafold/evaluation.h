#pragma once
// Builds and measures the frames of a project (one call for the CLI, the GUI and the tests).

#include "rotafold/collision.h"
#include "rotafold/gap.h"
#include "rotafold/metrics.h"
#include "rotafold/project.h"
#include "rotafold/segment_builder.h"

namespace rotafold {

struct FrameEvaluation {
    SegmentShape shape;
    SegmentMetrics metrics;
    GapMetrics gap;          // the paper's connectivity metric for the stored pose
    GapMetrics materialGap;  // the same point of paper seen from both sides
    CollisionReport collisions;
};

// Throws InvalidInputError / GeometryError when the pattern or sampling is unusable.
SegmentBuilder makeBuilder(const Project& project, const Sampling& sampling);

// The segment of key frame `index` at the builder's sampling, with its flat-limit direction.
SegmentShape buildKeyFrame(const SegmentBuilder& builder, const Project& project, int index);
FrameEvaluation evaluateKeyFrame(const SegmentBuilder& builder, const Project& project, int index,
                                 const CollisionOptions& collisionOptions = {});

}  // namespace rotafold
