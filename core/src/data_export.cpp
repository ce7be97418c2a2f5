#include "rotafold/data_export.h"

#include <numbers>
#include <sstream>

#include "rotafold/error.h"

namespace rotafold {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

void checkFrames(const Project& project, const std::vector<FrameResult>& frames) {
    if (static_cast<int>(frames.size()) != project.motion.frameCount) {
        throw InvalidInputError("the evaluated motion has " + std::to_string(frames.size()) +
                                " frames but the project " +
                                std::to_string(project.motion.frameCount) +
                                ": evaluate the project again before exporting");
    }
}

std::string keyName(const Project& project, const FrameResult& frame) {
    const int key = frame.state.keyIndex;
    return key >= 0 ? csvField(project.keyFrames[key].name) : std::string();
}

const char* poseSource(const FrameResult& frame) {
    if (frame.state.keyIndex >= 0) {
        return "key frame";
    }
    return frame.poseOptimization ? "optimised" : "interpolated";
}

// A frame is in the table when it was evaluated (its shape has vertices).
bool evaluated(const FrameResult& frame) {
    return !frame.evaluation.shape.vertices3d.empty();
}

}  // namespace

std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos) {
        return text;
    }
    std::string out = "\"";
    for (char c : text) {
        out += c;
        if (c == '"') {
            out += '"';
        }
    }
    return out + "\"";
}

std::string metricsCsv(const Project& project, const std::vector<FrameResult>& frames) {
    checkFrames(project, frames);
    std::ostringstream out;
    out.precision(10);
    out << "frame,time,key_frame,pose,gap_mean_mm,gap_max_mm,material_gap_mean_mm,"
           "material_gap_max_mm,flatness_max_mm,angle_sum_error_max_deg,isometry_max_mm,"
           "ruling_crossings,valid,colliding_face_pairs,penetration_max_mm\r\n";
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const FrameResult& frame = frames[f];
        if (!evaluated(frame)) {
            continue;
        }
        const FrameEvaluation& e = frame.evaluation;
        out << f << ',' << project.frameTime(static_cast<int>(f)) << ',' << keyName(project, frame)
            << ',' << poseSource(frame) << ',' << e.gap.mean << ',' << e.gap.max << ','
            << e.materialGap.mean << ',' << e.materialGap.max << ',' << e.metrics.flatnessMax << ','
            << e.metrics.angleSumErrorMax << ',' << e.metrics.isometryMax << ','
            << e.metrics.rulingCrossingCount() << ',' << (frame.valid() ? "yes" : "no") << ','
            << e.collisions.modelPairCount << ',' << e.collisions.maxDepth << "\r\n";
    }
    return out.str();
}

std::string parametersCsv(const Project& project, const std::vector<FrameResult>& frames,
                          double creaseLength) {
    checkFrames(project, frames);
    std::ostringstream out;
    out.precision(12);
    out << "frame,time,key_frame,parameter,control_point,arc_length_mm,value\r\n";
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const FrameResult& frame = frames[f];
        if (!evaluated(frame)) {
            continue;
        }
        const FoldParameters& fold = frame.state.fold;
        // Each profile has its own evenly spaced control points along the crease.
        const std::pair<const char*, const std::vector<double>*> profiles[] = {
            {"fold_angle_deg", &fold.foldAngle}, {"torsion_per_mm", &fold.torsion}};
        for (const auto& [name, values] : profiles) {
            const std::size_t count = values->size();
            for (std::size_t i = 0; i < count; ++i) {
                const double s = count > 1 ? creaseLength * static_cast<double>(i) /
                                                 static_cast<double>(count - 1)
                                           : 0.0;
                const double scale = values == &fold.foldAngle ? kDegrees : 1.0;
                out << f << ',' << project.frameTime(static_cast<int>(f)) << ','
                    << keyName(project, frame) << ',' << name << ',' << i << ',' << s << ','
                    << (*values)[i] * scale << "\r\n";
            }
        }
    }
    return out.str();
}

}  // namespace rotafold
