// rotafold-cli import-prototype P.txt: a project from the research prototype's files.
#include <filesystem>
#include <iomanip>
#include <numbers>
#include <ostream>

#include "cli/common.h"
#include "rotafold/evaluation.h"
#include "rotafold/motion.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project_file.h"
#include "rotafold/prototype_files.h"

namespace rotafold::cli {

int importPrototype(const Arguments& arguments, std::ostream& out) {
    if (!arguments.count(Option::Segments)) {
        throw UsageError("import-prototype needs the number of segments: --segments N");
    }
    const int segments = *arguments.count(Option::Segments);
    const PrototypeCurve curve = readPrototypeCurve(arguments.file());
    std::optional<PrototypePose> pose;
    if (arguments.text(Option::Pose)) {
        pose = readPrototypePose(*arguments.text(Option::Pose));
    }
    const PrototypeImport imported = importPrototype(curve, pose, segments);
    const Project& project = imported.project;
    out << "imported " << arguments.file() << " (" << curve.alpha.size() << " control points)\n";
    for (const std::string& note : imported.notes) {
        out << "- " << note << '\n';
    }
    const SegmentBuilder builder = makeBuilder(project, project.exportSampling);
    CollisionOptions collisions;
    collisions.contactTolerance = std::max(project.motion.paperThickness, 1e-6);
    const int last = static_cast<int>(project.keyFrames.size()) - 1;
    const FrameEvaluation evaluation = evaluateKeyFrame(builder, project, last, collisions);
    out << "the imported state at n = " << project.exportSampling.creaseSamples << ": gap "
        << std::fixed << std::setprecision(3) << evaluation.gap.mean << " mm (max "
        << evaluation.gap.max << "), " << evaluation.metrics.rulingCrossingCount()
        << " ruling crossings, " << evaluation.collisions.modelPairCount
        << " colliding face pairs (deepest " << evaluation.collisions.maxDepth << " mm), flatness "
        << std::scientific << std::setprecision(2) << evaluation.metrics.flatnessMax << " mm\n"
        << std::defaultfloat << std::setprecision(6);
    // What the pose optimisation would make of it (the file keeps the prototype's pose).
    PoseOptimizerOptions poseOptions = reproduciblePoseOptions();
    poseOptions.gapSamples = project.exportSampling.gapSamples;
    const PoseOptimization optimised =
        PoseOptimizer(poseOptions)
            .optimize(evaluation.shape, builder.pattern(), project.keyFrames[last].pose);
    out << "with its pose optimised (optimize-pose) the gap would be " << std::fixed
        << std::setprecision(3) << optimised.gapAfter << " mm (max " << optimised.maxGapAfter
        << ")\n"
        << std::defaultfloat << std::setprecision(6);
    std::string target;
    if (arguments.text(Option::Output)) {
        target = *arguments.text(Option::Output);
    } else {
        target = std::filesystem::path(arguments.file()).replace_extension(".rfold").string();
    }
    writeProjectFile(target, project);
    out << "wrote " << target << '\n';
    return kOk;
}

}  // namespace rotafold::cli
