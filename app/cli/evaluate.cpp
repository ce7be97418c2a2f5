// rotafold-cli evaluate FILE: the measures of every frame, the key frames or one frame, as a
// table or as JSON.
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>

#include "cli/common.h"
#include "rotafold/motion.h"

namespace rotafold::cli {

namespace {

nlohmann::json frameJson(const FrameResult& result, const Project& project, int frameNumber,
                         const Sampling& sampling, bool detail) {
    const FrameEvaluation& e = result.evaluation;
    const int keyIndex = result.state.keyIndex;
    nlohmann::json crossings = nlohmann::json::array();
    for (const RulingCrossing& c : e.metrics.crossings) {
        crossings.push_back({{"side", c.side == Side::Left ? "left" : "right"},
                             {"ruling", c.first},
                             {c.withCrease ? "crease_interval" : "other_ruling", c.second},
                             {"x_mm", c.location.x()},
                             {"y_mm", c.location.y()}});
    }
    nlohmann::json collisions{{"model_pairs", e.collisions.modelPairCount},
                              {"max_depth_mm", e.collisions.maxDepth},
                              {"faces", e.collisions.collidingFaces}};
    if (detail) {
        nlohmann::json pairs = nlohmann::json::array();
        for (const FaceCollision& c : e.collisions.collisions) {
            pairs.push_back({{"face", c.faceA},
                             {"other_segment", c.copy},
                             {"other_face", c.faceB},
                             {"depth_mm", c.depth},
                             {"point_mm", {c.point.x(), c.point.y(), c.point.z()}}});
        }
        collisions["pairs"] = std::move(pairs);
    }
    nlohmann::json frame{
        {"frame", frameNumber},
        {"time", project.frameTime(frameNumber)},
        {"key_frame", keyIndex >= 0 ? nlohmann::json(keyIndex) : nlohmann::json()},
        {"name", keyIndex >= 0 ? project.keyFrames[keyIndex].name : ""},
        {"pose",
         keyIndex >= 0 ? "key frame" : (result.poseOptimization ? "optimised" : "interpolated")},
        {"monotone_cubic_rejected", result.cubicRejected},
        {"crease_samples", sampling.creaseSamples},
        {"flatness_mm", e.metrics.flatnessMax},
        {"angle_sum_deg", e.metrics.angleSumErrorMax},
        {"isometry_mm", e.metrics.isometryMax},
        {"fold_error_deg", e.metrics.foldErrorMax},
        {"ruling_crossings", e.metrics.rulingCrossingCount()},
        {"crossings", crossings},
        {"focal_violations", e.metrics.focal.violations},
        {"tangent_rulings", e.metrics.tangentRulings},
        {"valid", e.metrics.valid()},
        {"gap_samples", sampling.gapSamples},
        {"gap_mean_mm", e.gap.mean},
        {"gap_max_mm", e.gap.max},
        {"gap_rms_mm", e.gap.rms},
        {"material_gap_mean_mm", e.materialGap.mean},
        {"material_gap_max_mm", e.materialGap.max},
        {"collisions", collisions}};
    if (std::isfinite(e.metrics.focal.margin)) {
        frame["focal_margin"] = e.metrics.focal.margin;
    }
    if (detail) {
        nlohmann::json samples = nlohmann::json::array();
        for (std::size_t k = 0; k < e.gap.distance.size(); ++k) {
            samples.push_back({{"u_mm", e.gap.arcLength[k]},
                               {"gap_mm", e.gap.distance[k]},
                               {"material_gap_mm", e.materialGap.distance[k]}});
        }
        frame["gap_per_sample"] = std::move(samples);
    }
    return frame;
}

void printDetail(const FrameEvaluation& e, std::ostream& out) {
    out << "    gap per sample (u mm: paper metric / material mm)\n";
    for (std::size_t k = 0; k < e.gap.distance.size(); ++k) {
        out << "      " << std::fixed << std::setprecision(3) << std::setw(8) << e.gap.arcLength[k]
            << ": " << std::setprecision(4) << std::setw(8) << e.gap.distance[k] << " / "
            << std::setw(8) << e.materialGap.distance[k] << '\n';
    }
    for (const RulingCrossing& c : e.metrics.crossings) {
        out << "    crossing: " << (c.side == Side::Left ? "left" : "right") << " ruling "
            << c.first << (c.withCrease ? " hits crease interval " : " crosses ruling ") << c.second
            << " at (" << std::setprecision(2) << c.location.x() << ", " << c.location.y()
            << ") mm\n";
    }
    for (const FaceCollision& c : e.collisions.collisions) {
        out << "    collision: face " << c.faceA << " with face " << c.faceB << " of segment "
            << c.copy << ", depth " << std::setprecision(4) << c.depth << " mm at ("
            << std::setprecision(1) << c.point.x() << ", " << c.point.y() << ", " << c.point.z()
            << ") mm\n";
    }
    out << std::defaultfloat << std::setprecision(6);
}
}  // namespace

int evaluate(const Arguments& arguments, std::ostream& out) {
    const Project project = loadProject(arguments.file());
    const Sampling sampling = samplingFor(project, arguments);
    const std::vector<int> frames = selectedFrames(project, arguments);
    MotionEvaluationOptions evaluation;
    evaluation.sampling = sampling;
    evaluation.contactTolerance = arguments.length(Option::ContactTolerance);
    evaluation.onlyFrames = frames;
    MotionEvaluator evaluator;
    const MotionEvaluationReport report = evaluator.evaluate(project, evaluation);
    nlohmann::json results = nlohmann::json::array();
    if (!arguments.flag(Option::Json)) {
        out << "n = " << sampling.creaseSamples << " crease samples, K = " << sampling.gapSamples
            << " gap samples; " << frames.size() << " of " << project.motion.frameCount
            << " frames, " << interpolationName(project.motion.interpolation) << ", pose "
            << (project.motion.optimisePoseEveryFrame ? "re-optimised" : "interpolated")
            << ", contact below "
            << arguments.length(Option::ContactTolerance).value_or(project.motion.paperThickness)
            << " mm (" << std::fixed << std::setprecision(3) << report.seconds << " s)\n"
            << std::defaultfloat << std::setprecision(6);
        out << std::left << std::setw(6) << "frame" << std::setw(keyNameWidth(project))
            << "key frame" << std::right << std::setw(13) << "flatness mm" << std::setw(14)
            << "angle sum deg" << std::setw(13) << "isometry mm" << std::setw(10) << "crossings"
            << std::setw(12) << "gap mean mm" << std::setw(11) << "gap max mm" << std::setw(11)
            << "collisions" << std::setw(10) << "depth mm"
            << "  valid\n";
    }
    for (int f : frames) {
        const FrameResult& result = evaluator.frames()[f];
        const FrameEvaluation& e = result.evaluation;
        if (arguments.flag(Option::Json)) {
            results.push_back(
                frameJson(result, project, f, sampling, arguments.flag(Option::Detail)));
            continue;
        }
        const int key = result.state.keyIndex;
        out << std::left << std::setw(6) << f << std::setw(keyNameWidth(project))
            << (key >= 0 ? project.keyFrames[key].name : "") << std::right << std::scientific
            << std::setprecision(2) << std::setw(13) << e.metrics.flatnessMax << std::setw(14)
            << e.metrics.angleSumErrorMax << std::setw(13) << e.metrics.isometryMax
            << std::defaultfloat << std::setw(10) << e.metrics.rulingCrossingCount() << std::fixed
            << std::setprecision(4) << std::setw(12) << e.gap.mean << std::setw(11) << e.gap.max
            << std::setw(11) << e.collisions.modelPairCount << std::setw(10)
            << e.collisions.maxDepth << std::defaultfloat << std::setprecision(6) << "  "
            << (e.metrics.valid() ? "yes" : "NO") << '\n';
        if (arguments.flag(Option::Detail)) {
            printDetail(e, out);
        }
    }
    if (arguments.flag(Option::Json)) {
        out << results.dump(2) << '\n';
    }
    return kOk;
}

}  // namespace rotafold::cli
