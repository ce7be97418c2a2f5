// rotafold-cli optimize-pose FILE: the key frames' poses optimised to close the gaps (MATH.md
// §5.5).
#include <chrono>
#include <iomanip>
#include <ostream>

#include "cli/common.h"
#include "rotafold/evaluation.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project_file.h"

namespace rotafold::cli {

int optimizePose(const Arguments& arguments, std::ostream& out) {
    Project project = loadProject(arguments.file());
    const Sampling sampling = samplingFor(project, arguments);
    const SegmentBuilder builder = makeBuilder(project, sampling);
    PoseOptimizerOptions optimizerOptions;
    optimizerOptions.gapSamples = sampling.gapSamples;
    optimizerOptions.constraint =
        arguments.flag(Option::ApexOnAxis) ? PoseConstraint::ApexOnAxis : PoseConstraint::Free;
    optimizerOptions.definition = arguments.flag(Option::MaterialGap)
                                      ? GapDefinition::Material
                                      : GapDefinition::PointToPolyline;
    PoseOptimizer optimizer(optimizerOptions);
    out << "n = " << sampling.creaseSamples << " crease samples, K = " << sampling.gapSamples
        << (arguments.flag(Option::MaterialGap) ? " material" : "") << " gap samples"
        << (arguments.flag(Option::ApexOnAxis) ? ", apex held on the axis" : "") << '\n';
    out << std::left << std::setw(4) << "#" << std::setw(keyNameWidth(project)) << "key frame"
        << std::right << std::setw(13) << "gap before" << std::setw(12) << "gap after"
        << std::setw(11) << "max after" << std::setw(12) << "apex-axis" << std::setw(7) << "iter"
        << std::setw(9) << "ms"
        << "  start / stop\n";
    for (int index : selectedKeyFrames(project, arguments)) {
        KeyFrame& key = project.keyFrames[index];
        const SegmentShape shape = buildKeyFrame(builder, project, index);
        const auto begin = std::chrono::steady_clock::now();
        const PoseOptimization result = optimizer.optimize(shape, builder.pattern(), key.pose);
        const double milliseconds =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin)
                .count();
        key.pose = result.pose;
        out << std::left << std::setw(4) << index << std::setw(keyNameWidth(project)) << key.name
            << std::right << std::fixed << std::setprecision(4) << std::setw(13) << result.gapBefore
            << std::setw(12) << result.gapAfter << std::setw(11) << result.maxGapAfter
            << std::setw(12) << result.apexAxisDistance << std::setw(7) << result.iterations
            << std::setprecision(1) << std::setw(9) << milliseconds << "  "
            << toString(result.start) << " / " << toString(result.stopReason) << '\n'
            << std::defaultfloat << std::setprecision(6);
    }
    const std::string target = projectTarget(arguments);
    writeProjectFile(target, project);
    out << "wrote " << target << '\n';
    return kOk;
}

}  // namespace rotafold::cli
