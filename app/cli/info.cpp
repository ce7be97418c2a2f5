// rotafold-cli info FILE: the pattern, samplings, motion and key frames of a project.
#include <iomanip>
#include <numbers>
#include <ostream>

#include "cli/common.h"
#include "rotafold/crease_pattern.h"

namespace rotafold::cli {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

}  // namespace

int info(const Arguments& arguments, std::ostream& out) {
    const Project project = loadProject(arguments.file());
    const CreasePattern pattern(project.pattern, project.exportSampling.curveSegments);
    const CreasePatternSpec& spec = project.pattern;
    out << "Project      " << (project.title.empty() ? "(untitled)" : project.title) << '\n';
    out << "Segments     N = " << spec.segmentCount << " (" << 360.0 / spec.segmentCount
        << " degrees each)\n";
    out << "Boundary     length " << spec.boundaryLength << " mm, curvature k2D "
        << spec.boundaryCurvature << " /mm\n";
    out << "Rim          "
        << (spec.rim == RimShape::Arc ? "circular arc (disk sheet)" : "straight (polygon sheet)")
        << '\n';
    out << "Crease       start angle " << spec.creaseStartAngle * kDegrees << " deg, "
        << spec.creaseCurvature.size()
        << " curvature control value(s), length L = " << std::setprecision(10)
        << pattern.creaseLength() << std::setprecision(6) << " mm\n";
    auto sampling = [&](const char* what, const Sampling& s) {
        out << what << "n = " << s.creaseSamples << " crease samples, " << s.integratorSubsteps
            << " integrator sub-steps, K = " << s.gapSamples << " gap samples\n";
    };
    sampling("Editing      ", project.editSampling);
    sampling("Export       ", project.exportSampling);
    out << "Motion       " << project.motion.frameCount << " frames, "
        << interpolationName(project.motion.interpolation) << " interpolation, pose "
        << (project.motion.optimisePoseEveryFrame ? "re-optimised in every frame"
                                                  : "interpolated between key frames")
        << ", paper " << project.motion.paperThickness << " mm thick\n";
    out << "Key frames   " << project.keyFrames.size() << '\n';
    for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
        const KeyFrame& key = project.keyFrames[k];
        double low = 1e9, high = -1e9;
        for (double rho : key.fold.foldAngle) {
            low = std::min(low, rho * kDegrees);
            high = std::max(high, rho * kDegrees);
        }
        out << "  " << k << "  " << std::left << std::setw(keyNameWidth(project)) << key.name
            << std::right << " frame " << std::setw(4) << key.frame << "  fold " << low << " .. "
            << high << " deg  (" << key.fold.foldAngle.size() << " fold, "
            << key.fold.torsion.size() << " torsion control values)";
        if (key.rulings) {
            out << ", designed by its rulings (" << key.rulings->leftAngle.size() << " a side)";
        }
        out << '\n';
    }
    return kOk;
}

}  // namespace rotafold::cli
