// rotafold-cli optimize-motion FILE: Generate Motion (MATH.md §10, motion generation).
#include <algorithm>
#include <ostream>

#include "cli/common.h"
#include "rotafold/motion_generator.h"
#include "rotafold/project_file.h"

namespace rotafold::cli {

int optimizeMotion(const Arguments& arguments, std::ostream& out) {
    const Project project = loadProject(arguments.file());
    MotionGenerationOptions generation;
    generation.meanGapTolerance =
        arguments.length(Option::Tolerance).value_or(generation.meanGapTolerance);
    generation.maxGapTolerance =
        arguments.length(Option::MaxTolerance).value_or(generation.maxGapTolerance);
    generation.maxKeyFrames =
        arguments.count(Option::MaxKeyFrames).value_or(generation.maxKeyFrames);
    generation.shape.maxEvaluations =
        arguments.count(Option::Evaluations).value_or(generation.shape.maxEvaluations);
    generation.contactTolerance = arguments.length(Option::ContactTolerance);
    generation.gap = arguments.flag(Option::MaterialGap) ? GapDefinition::Material
                                                         : GapDefinition::PointToPolyline;
    generation.finalFoldMayMove = !arguments.flag(Option::KeepFinalFold);
    const std::string target = projectTarget(arguments);
    const MotionGeneration result = generateMotion(
        project, generation, nullptr, [&out](const std::string& stage) { out << stage << '\n'; });
    for (const MotionGenerationStep& step : result.steps) {
        out << "  frame " << step.frame << " (" << step.why << "): mean gap " << step.gapBefore
            << " -> " << step.gapAfter << " mm\n";
    }
    if (!result.finalSearch.empty()) {
        out << "final state: " << result.finalSearch << ", " << result.controlValues
            << " control values\n";
    }
    out << result.summary() << '\n';
    constexpr std::size_t kListed = 10;
    for (std::size_t k = 0; k < std::min(kListed, result.misses.size()); ++k) {
        const MotionGenerationMiss& miss = result.misses[k];
        out << "  misses: frame " << miss.frame << " (" << miss.why << "): mean "
            << (result.gap == GapDefinition::Material ? "material gap " : "gap ") << miss.meanGap
            << " mm, largest " << miss.maxGap << " mm";
        if (miss.collisionDepth > 0.0) {
            out << ", " << miss.collisionDepth << " mm deep";
        }
        out << '\n';
    }
    if (result.misses.size() > kListed) {
        out << "  … and " << result.misses.size() - kListed << " more frame(s)\n";
    }
    writeProjectFile(target, result.project);
    out << "wrote " << target << '\n';
    // The motion is written either way (it is better than the start); the exit code says whether
    // it meets the tolerances.
    return result.stop == MotionGenerationStop::WithinTolerance ? kOk : kBadInput;
}

}  // namespace rotafold::cli
