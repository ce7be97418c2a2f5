#include "rotafold/ruling_edit.h"

#include "rotafold/error.h"
#include "rotafold/motion.h"
#include "rotafold/segment_builder.h"

namespace rotafold {

namespace {

SegmentMetrics measureFold(const SegmentBuilder& builder, const FrameFold& state) {
    BuildOptions options;
    options.flatLimitDirection = state.flatLimitDirection;
    options.rulingsOnly = true;  // what validity reads (measureRulings)
    return measureRulings(builder.build(state.fold, options));
}

std::string describeInvalid(const SegmentMetrics& metrics) {
    if (metrics.rulingCrossingCount() > 0 || metrics.focal.violations > 0) {
        return "the rulings cross inside the paper (" +
               std::to_string(metrics.rulingCrossingCount()) + " crossing pairs, " +
               std::to_string(metrics.focal.violations) + " samples where neighbours meet)";
    }
    if (metrics.tangentRulings > 0) {
        return "rulings run tangent to the crease at " + std::to_string(metrics.tangentRulings) +
               " samples";
    }
    return "the fold is not feasible";
}

}  // namespace

FrameFold frameFold(const Project& project, int frame) {
    if (frame < 0 || frame >= project.motion.frameCount) {
        throw InvalidInputError("there is no frame " + std::to_string(frame) +
                                " (the motion has frames 0 to " +
                                std::to_string(project.motion.frameCount - 1) + ")");
    }
    const int key = project.keyFrameAt(frame);
    if (key >= 0) {
        return {project.keyFrames[key].fold, project.flatLimitDirection(key)};
    }
    std::vector<SegmentPose> poses;
    for (const KeyFrame& k : project.keyFrames) {
        poses.push_back(k.pose);  // the fold does not depend on them
    }
    const FrameState state =
        MotionInterpolator(project, std::move(poses)).frame(frame, project.motion.interpolation);
    return {state.fold, state.flatLimitDirection};
}

RulingParameters frameRulings(const Project& project, int frame, int count) {
    const FrameFold state = frameFold(project, frame);
    return rulingsOfFold(CreasePattern(project.pattern), state.fold, count,
                         state.flatLimitDirection);
}

RulingEdit designFrameByRulings(const Project& project, int frame, RulingParameters design,
                                const Sampling& checkSampling, const RulingFitOptions& options) {
    return designFrameByRulings(project, frame, std::move(design),
                                SegmentBuilder(CreasePattern(project.pattern), checkSampling),
                                options);
}

RulingEdit designFrameByRulings(const Project& project, int frame, RulingParameters design,
                                const SegmentBuilder& checkBuilder,
                                const RulingFitOptions& options) {
    const CreasePattern& pattern = checkBuilder.pattern();
    if (!(pattern.spec() == project.pattern &&
          pattern.curveSegments() == CreasePattern::kDefaultCurveSegments)) {
        throw InvalidInputError(
            "designing by rulings needs the builder of the project's own pattern with " +
            std::to_string(CreasePattern::kDefaultCurveSegments) + " curve segments");
    }
    const Sampling& checkSampling = checkBuilder.sampling();
    RulingEdit edit;
    edit.index = project.keyFrameAt(frame);
    const FrameFold before = frameFold(project, frame);
    const double anchor = before.fold.foldAngle[0];
    if (before.fold.isFlat() || anchor == 0.0) {
        throw GeometryError("frame " + std::to_string(frame) +
                            (before.fold.isFlat() ? " is flat" : " is flat at the crease start") +
                            ": rulings do not determine how far flat paper is folded; give the "
                            "frame a fold angle first, then design its rulings");
    }
    design.foldAngleAtStart = anchor;
    edit.fit = fitFoldToRulings(pattern, design, before.fold, options);
    if (edit.index >= 0) {
        edit.key = project.keyFrames[edit.index];
    } else {
        edit.key = keyFrameFromFrame(project, frame, checkSampling);
        edit.index = project.keyFrameInsertionIndex(frame);
        edit.inserted = true;
    }
    edit.key.fold = edit.fit.fold;
    // A dragged handle turns one ruling and the others follow as the fold must: the design is
    // then what the frame shows (meeting its fold exactly, so that it reads back bit for bit);
    // a whole design given at once keeps the angles asked for.
    if (options.emphasised) {
        design = edit.fit.achieved;
        design.foldAngleAtStart = anchor;
    }
    edit.key.rulings = design;
    // The new shape, and the old one, judged the same way.
    edit.metrics = measureFold(checkBuilder, {edit.key.fold, std::nullopt});
    if (!edit.metrics.valid() && measureFold(checkBuilder, before).valid()) {
        throw GeometryError("these rulings are refused: " + describeInvalid(edit.metrics) +
                            " at n = " + std::to_string(checkSampling.creaseSamples) +
                            " crease samples; the frame keeps its rulings");
    }
    return edit;
}

void applyRulingEdit(Project& project, const RulingEdit& edit) {
    if (edit.inserted) {
        project.keyFrames.insert(project.keyFrames.begin() + edit.index, edit.key);
    } else {
        project.keyFrames[edit.index] = edit.key;
    }
}

}  // namespace rotafold
