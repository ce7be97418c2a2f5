#pragma once
// What the FOLD exports of both mesh layouts share (fold_format.cpp, fold_sheet_export.cpp): the
// JSON of coordinates, edge kinds, the sampling and a frame's Rotafold metadata.

#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "rotafold/export_frames.h"
#include "rotafold/project.h"

namespace rotafold::fold_json {

// ordered_json keeps FOLD's keys in a readable order: file_ first, then frame_, then arrays.
using json = nlohmann::ordered_json;
constexpr double kDegrees = 180.0 / std::numbers::pi;

inline json coordinates2d(const std::vector<Eigen::Vector2d>& points) {
    json array = json::array();
    for (const Eigen::Vector2d& p : points) {
        array.push_back({p.x(), p.y()});
    }
    return array;
}

inline json coordinates3d(const std::vector<Eigen::Vector3d>& points) {
    json array = json::array();
    for (const Eigen::Vector3d& p : points) {
        array.push_back({p.x(), p.y(), p.z()});
    }
    return array;
}

inline const char* edgeKindName(EdgeKind kind) {
    switch (kind) {
        case EdgeKind::CentralCrease:
            return "central";
        case EdgeKind::BoundaryCrease:
            return "boundary";
        case EdgeKind::PaperEdge:
            return "edge";
        case EdgeKind::Ruling:
            return "ruling";
        case EdgeKind::Join:
            return "join";
    }
    return "ruling";
}

inline json samplingJson(const Sampling& sampling) {
    return json{{"crease_samples", sampling.creaseSamples},
                {"integrator_substeps", sampling.integratorSubsteps},
                {"gap_samples", sampling.gapSamples},
                {"curve_segments", sampling.curveSegments}};
}

// The file's own keys and the crease pattern's frame keys, in FOLD's order.
inline void writeFileHeader(const std::string& creator, const std::string& title,
                            std::size_t frameCount, json attributes, json& root) {
    root["file_spec"] = 1.2;
    root["file_creator"] = creator;
    root["file_title"] = title;
    root["file_classes"] = json::array({frameCount > 1 ? "animation" : "singleModel"});
    root["frame_title"] = "crease pattern";
    root["frame_classes"] = json::array({"creasePattern"});
    root["frame_attributes"] = std::move(attributes);
    root["frame_unit"] = "mm";
}

// The frame's key frame, position, time, pose and fold under rotafold: keys.
inline void writeFrameMetadata(const Project& project, const ExportedFrame& key, json& frame) {
    if (key.keyIndex >= 0) {
        frame["rotafold:key_frame_index"] = key.keyIndex;
    }
    frame["rotafold:frame"] = key.frame;
    frame["rotafold:time"] = project.frameTime(key.frame);
    const Eigen::Quaterniond& q = key.pose.rotation;
    frame["rotafold:pose"] =
        json{{"rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
             {"translation_mm",
              {key.pose.translation.x(), key.pose.translation.y(), key.pose.translation.z()}}};
    frame["rotafold:fold_angle_rad"] = key.fold.foldAngle;
    frame["rotafold:torsion_per_mm"] = key.fold.torsion;
}

}  // namespace rotafold::fold_json

namespace rotafold {
// The sheet layout of exportFold (fold_sheet_export.cpp).
std::string exportFoldSheet(const Project& project, const ExportOptions& options);
}  // namespace rotafold
