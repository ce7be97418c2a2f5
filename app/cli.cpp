#include "cli.h"

#include <QGuiApplication>
#include <algorithm>
#include <cctype>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "rotafold/crease_pattern_print.h"
#include "rotafold/data_export.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/fold_format.h"
#include "rotafold/mesh_export.h"
#include "rotafold/metrics_chart_page.h"
#include "rotafold/model/page_painter.h"
#ifdef ROTAFOLD_HAVE_RENDER
#include "rotafold/render/animation_export.h"
#endif
#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/pose_optimizer.h"
#include "rotafold/project_file.h"

namespace rotafold::cli {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

const char* const kUsageText =
    "Usage: rotafold-cli COMMAND FILE [OPTIONS]\n"
    "\n"
    "Commands:\n"
    "  info FILE                      pattern, sampling, motion and key frames of a project\n"
    "  evaluate FILE [--frames all|keys | --frame K] [--json] [--detail] [--samples N]\n"
    "               [--contact-tolerance MM]\n"
    "                                 developability, ruling crossings, gaps and collisions of\n"
    "                                 every frame of the motion (default), of the key frames, or\n"
    "                                 of frame K (a number, or a key frame's name), each with the\n"
    "                                 pose the motion gives it; --detail adds the gap at every\n"
    "                                 sample, each crossing and each colliding face pair; faces\n"
    "                                 piercing each other by less than --contact-tolerance\n"
    "                                 (default: the project's paper thickness) count as touching\n"
    "  optimize-pose FILE [--frame K] [--apex-on-axis] [--material-gap] [--samples N]\n"
    "                [-o OUT]         optimise the segment pose of key frame K (default: every\n"
    "                                 key frame) to close the gaps (the paper's metric, or the\n"
    "                                 distance of the same point of paper seen from both\n"
    "                                 segments); writes the project back to FILE, or to OUT\n"
    "  optimize-motion FILE [--tolerance MM] [--max-tolerance MM] [--max-key-frames N]\n"
    "                  [--evaluations N] [--contact-tolerance MM] [--material-gap]\n"
    "                  [--keep-final-fold] [-o OUT]\n"
    "                                 generate the motion from the flat and the final key frame:\n"
    "                                 key frames with optimised shapes are added where frames\n"
    "                                 exceed the mean gap (default 0.25 mm) or the largest gap\n"
    "                                 (1 mm), have invalid rulings or collide (deeper than the\n"
    "                                 contact tolerance, default: the paper's thickness),\n"
    "                                 all checked at the export sampling (--material-gap: the\n"
    "                                 tolerances judge the material gap); a final state that\n"
    "                                 does not close near its fold is folded to the nearest\n"
    "                                 mean fold where its seam closes (--keep-final-fold: kept,\n"
    "                                 and where it would close is reported); writes FILE back,\n"
    "                                 or OUT; exit code 1 when the tolerances are not reached\n"
    "  add-keyframe FILE --frame K [-o OUT]\n"
    "                                 turn interpolated frame K into a key frame (its shape and\n"
    "                                 its evaluated pose); writes FILE back, or OUT\n"
    "  export FILE -o OUT [--format F] [--frame K | --frames all|keys] [--samples N]\n"
    "                                 F (default: from OUT's extension):\n"
    "                                 fold  FOLD 1.2: the key frames (default), frame K, or\n"
    "                                       every frame (--frames all: an animation)\n"
    "                                 obj, ply, stl, gltf, glb  the folded mesh of frame K, or a\n"
    "                                       numbered series OUT-FFFF.ext (default: key frames)\n"
    "                                 svg, pdf  the crease pattern at 1:1 with the rulings of\n"
    "                                       frame K (default: the last key frame):\n"
    "                                       [--page A4|A3|Letter|…|fit|WxH] [--landscape]\n"
    "                                       [--margin MM] [--overlap MM] [--rulings]\n"
    "                                       [--style colour|dashes]; several pages when the\n"
    "                                       sheet is larger (SVG: OUT-NNNN.svg)\n"
    "                                 metrics-csv, parameters-csv  a table of every frame\n"
    "                                 chart-svg, chart-png  the metrics chart\n"
    "                                       [--size WxH (mm, default 160x90)] [--dpi D]\n"
    "                                 png (a numbered sequence), gif, video (.mp4, .mkv,\n"
    "                                       .webm, .ogv)  the motion rendered from the default\n"
    "                                       view [--resolution WxH (pixels, default 960x720)]\n"
    "                                       [--fps F (default 24)] [--frames all|keys];\n"
    "                                       needs a display: run under xvfb-run -a\n"
    "\n"
    "FILE is a project (.rfold) or a FOLD file that Rotafold exported (.fold: its project is\n"
    "imported; commands that change the project then need -o OUT.rfold).\n"
    "\n"
    "Options:\n"
    "  --samples N    crease samples (default: the project's export sampling)\n"
    "  --gap-samples COUNT  samples along the boundary crease for the gap (default: the\n"
    "                 project's, normally 100; compare gaps at the same count)\n"
    "  -h, --help     this text;  --version  the version\n"
    "\n"
    "Exit codes: 0 success, 1 bad input (the message says why), 2 usage error.\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Options {
    std::string command;
    std::string file;
    std::optional<std::string> frame;
    std::optional<std::string> frames;  // "all" or "keys"
    bool allFrames = false;
    std::optional<std::string> format;
    std::optional<std::string> output;
    std::optional<int> samples;
    std::optional<int> gapSamples;
    bool json = false;
    bool detail = false;
    bool apexOnAxis = false;
    bool materialGap = false;
    bool keepFinalFold = false;
    std::optional<double> contactTolerance;  // the project's paper thickness when not given
    // Printed crease pattern and charts.
    std::optional<std::string> page;
    std::optional<double> margin, overlap;
    bool landscape = false;
    std::optional<std::string> style;
    bool rulings = false;
    std::optional<std::string> size;
    std::optional<double> dpi;
    // Motion generation.
    std::optional<double> tolerance, maxTolerance;
    std::optional<int> maxKeyFrames, evaluations;
    // Animations.
    std::optional<std::string> resolution;
    std::optional<double> fps;
};

double parseLength(const std::string& text, const std::string& option) {
    try {
        std::size_t used = 0;
        const double value = std::stod(text, &used);
        if (used == text.size() && std::isfinite(value) && value >= 0.0) {
            return value;
        }
    } catch (const std::exception&) {
    }
    throw UsageError(option + " needs a length in mm, 0 or more (got '" + text + "')");
}

int parsePositiveInt(const std::string& text, const std::string& option) {
    try {
        std::size_t used = 0;
        const int value = std::stoi(text, &used);
        if (used == text.size() && value > 0) {
            return value;
        }
    } catch (const std::exception&) {
    }
    throw UsageError(option + " needs a positive whole number (got '" + text + "')");
}

Options parse(const std::vector<std::string>& arguments) {
    Options options;
    std::vector<std::string> positional;
    for (std::size_t k = 0; k < arguments.size(); ++k) {
        const std::string& a = arguments[k];
        auto value = [&]() -> std::string {
            if (k + 1 >= arguments.size()) {
                throw UsageError(a + " needs a value");
            }
            return arguments[++k];
        };
        if (a == "--frame") {
            options.frame = value();
        } else if (a == "--frames") {
            options.frames = value();
            if (*options.frames != "all" && *options.frames != "keys") {
                throw UsageError("--frames takes all or keys (got '" + *options.frames + "')");
            }
        } else if (a == "--all-frames") {
            options.allFrames = true;
        } else if (a == "--format") {
            options.format = value();
        } else if (a == "-o" || a == "--output") {
            options.output = value();
        } else if (a == "--samples") {
            options.samples = parsePositiveInt(value(), a);
        } else if (a == "--gap-samples") {
            options.gapSamples = parsePositiveInt(value(), a);
        } else if (a == "--json") {
            options.json = true;
        } else if (a == "--detail") {
            options.detail = true;
        } else if (a == "--apex-on-axis") {
            options.apexOnAxis = true;
        } else if (a == "--contact-tolerance") {
            options.contactTolerance = parseLength(value(), a);
        } else if (a == "--tolerance") {
            options.tolerance = parseLength(value(), a);
        } else if (a == "--max-tolerance") {
            options.maxTolerance = parseLength(value(), a);
        } else if (a == "--max-key-frames") {
            options.maxKeyFrames = parsePositiveInt(value(), a);
        } else if (a == "--evaluations") {
            options.evaluations = parsePositiveInt(value(), a);
        } else if (a == "--material-gap") {
            options.materialGap = true;
        } else if (a == "--keep-final-fold") {
            options.keepFinalFold = true;
        } else if (a == "--page") {
            options.page = value();
        } else if (a == "--margin") {
            options.margin = parseLength(value(), a);
        } else if (a == "--overlap") {
            options.overlap = parseLength(value(), a);
        } else if (a == "--landscape") {
            options.landscape = true;
        } else if (a == "--style") {
            options.style = value();
        } else if (a == "--rulings") {
            options.rulings = true;
        } else if (a == "--size") {
            options.size = value();
        } else if (a == "--dpi") {
            options.dpi = parseLength(value(), a);
        } else if (a == "--resolution") {
            options.resolution = value();
        } else if (a == "--fps") {
            options.fps = parseLength(value(), a);
        } else if (!a.empty() && a[0] == '-') {
            throw UsageError("unknown option '" + a + "'");
        } else {
            positional.push_back(a);
        }
    }
    if (positional.empty()) {
        throw UsageError("no command given");
    }
    options.command = positional[0];
    if (positional.size() < 2) {
        throw UsageError("'" + options.command + "' needs a project FILE");
    }
    if (positional.size() > 2) {
        throw UsageError("unexpected argument '" + positional[2] + "'");
    }
    options.file = positional[1];
    if (options.frame && (options.frames || options.allFrames)) {
        throw UsageError(
            "--frame selects one frame; it cannot be combined with --frames or "
            "--all-frames");
    }
    return options;
}

bool isFoldFile(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension == ".fold";
}

// A project file, or the FOLD file Rotafold exported from one (its project is imported).
Project loadProject(const std::string& path) {
    return isFoldFile(path) ? readFoldFile(path) : readProjectFile(path);
}

// Where a command that changes the project writes it: OUT, or FILE itself unless FILE is a FOLD
// export (a project file must not overwrite it).
std::string projectTarget(const Options& options) {
    if (!options.output && isFoldFile(options.file)) {
        throw UsageError("'" + options.file +
                         "' is a FOLD export: give -o OUT.rfold to write the project");
    }
    return options.output.value_or(options.file);
}

// A frame of the motion by number, or a key frame's by its name.
int findFrame(const Project& project, const std::string& which) {
    for (const KeyFrame& key : project.keyFrames) {
        if (key.name == which) {
            return key.frame;
        }
    }
    try {
        std::size_t used = 0;
        const int frame = std::stoi(which, &used);
        if (used == which.size() && frame >= 0 && frame < project.motion.frameCount) {
            return frame;
        }
    } catch (const std::exception&) {
    }
    throw InvalidInputError("there is no frame '" + which + "': give a frame from 0 to " +
                            std::to_string(project.motion.frameCount - 1) +
                            " or the name of a key frame");
}

// The key frame at frame K (number or name); an interpolated frame is an error.
int findKeyFrame(const Project& project, const std::string& which) {
    const int frame = findFrame(project, which);
    const int index = project.keyFrameAt(frame);
    if (index < 0) {
        throw InvalidInputError("frame " + std::to_string(frame) +
                                " is not a key frame (make it one with add-keyframe)");
    }
    return index;
}

std::vector<int> selectedKeyFrames(const Project& project, const Options& options) {
    if (options.frame) {
        return {findKeyFrame(project, *options.frame)};
    }
    std::vector<int> all(project.keyFrames.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
        all[k] = static_cast<int>(k);
    }
    return all;
}

std::vector<int> selectedFrames(const Project& project, const Options& options) {
    if (options.frame) {
        return {findFrame(project, *options.frame)};
    }
    std::vector<int> frames;
    if (options.frames.value_or("all") == "keys") {
        for (const KeyFrame& key : project.keyFrames) {
            frames.push_back(key.frame);
        }
        return frames;
    }
    for (int f = 0; f < project.motion.frameCount; ++f) {
        frames.push_back(f);
    }
    return frames;
}

Sampling samplingFor(const Project& project, const Options& options) {
    Sampling sampling = project.exportSampling;
    if (options.samples) {
        sampling.creaseSamples = *options.samples;
    }
    if (options.gapSamples) {
        sampling.gapSamples = *options.gapSamples;
    }
    sampling.validate();
    return sampling;
}

// The key-frame name column of the tables: wide enough for the longest name.
int keyNameWidth(const Project& project) {
    std::size_t width = 10;
    for (const KeyFrame& key : project.keyFrames) {
        width = std::max(width, key.name.size() + 1);
    }
    return static_cast<int>(width);
}

int info(const Options& options, std::ostream& out) {
    const Project project = loadProject(options.file);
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
            << key.fold.torsion.size() << " torsion control values)\n";
    }
    return kOk;
}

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

int evaluate(const Options& options, std::ostream& out) {
    const Project project = loadProject(options.file);
    const Sampling sampling = samplingFor(project, options);
    const std::vector<int> frames = selectedFrames(project, options);
    MotionEvaluationOptions evaluation;
    evaluation.sampling = sampling;
    evaluation.contactTolerance = options.contactTolerance;
    evaluation.onlyFrames = frames;
    MotionEvaluator evaluator;
    const MotionEvaluationReport report = evaluator.evaluate(project, evaluation);
    nlohmann::json results = nlohmann::json::array();
    if (!options.json) {
        out << "n = " << sampling.creaseSamples << " crease samples, K = " << sampling.gapSamples
            << " gap samples; " << frames.size() << " of " << project.motion.frameCount
            << " frames, " << interpolationName(project.motion.interpolation) << ", pose "
            << (project.motion.optimisePoseEveryFrame ? "re-optimised" : "interpolated")
            << ", contact below "
            << options.contactTolerance.value_or(project.motion.paperThickness) << " mm ("
            << std::fixed << std::setprecision(3) << report.seconds << " s)\n"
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
        if (options.json) {
            results.push_back(frameJson(result, project, f, sampling, options.detail));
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
        if (options.detail) {
            printDetail(e, out);
        }
    }
    if (options.json) {
        out << results.dump(2) << '\n';
    }
    return kOk;
}

int addKeyFrame(const Options& options, std::ostream& out) {
    if (!options.frame) {
        throw UsageError("add-keyframe needs the frame: --frame K");
    }
    Project project = loadProject(options.file);
    const int frame = findFrame(project, *options.frame);
    // The editing sampling, as the GUI's "add current frame as key frame".
    const KeyFrame key = keyFrameFromFrame(project, frame, project.editSampling);
    const int index = project.keyFrameInsertionIndex(frame);
    project.keyFrames.insert(project.keyFrames.begin() + index, key);
    const std::string target = projectTarget(options);
    writeProjectFile(target, project);
    out << "frame " << frame << " is now key frame " << index << " ('" << key.name << "'); wrote "
        << target << '\n';
    return kOk;
}

int optimizeMotion(const Options& options, std::ostream& out) {
    const Project project = loadProject(options.file);
    MotionGenerationOptions generation;
    generation.meanGapTolerance = options.tolerance.value_or(generation.meanGapTolerance);
    generation.maxGapTolerance = options.maxTolerance.value_or(generation.maxGapTolerance);
    generation.maxKeyFrames = options.maxKeyFrames.value_or(generation.maxKeyFrames);
    generation.shape.maxEvaluations = options.evaluations.value_or(generation.shape.maxEvaluations);
    generation.contactTolerance = options.contactTolerance;
    generation.gap = options.materialGap ? GapDefinition::Material : GapDefinition::PointToPolyline;
    generation.finalFoldMayMove = !options.keepFinalFold;
    const std::string target = projectTarget(options);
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

int optimizePose(const Options& options, std::ostream& out) {
    Project project = loadProject(options.file);
    const Sampling sampling = samplingFor(project, options);
    const SegmentBuilder builder = makeBuilder(project, sampling);
    PoseOptimizerOptions optimizerOptions;
    optimizerOptions.gapSamples = sampling.gapSamples;
    optimizerOptions.constraint =
        options.apexOnAxis ? PoseConstraint::ApexOnAxis : PoseConstraint::Free;
    optimizerOptions.definition =
        options.materialGap ? GapDefinition::Material : GapDefinition::PointToPolyline;
    PoseOptimizer optimizer(optimizerOptions);
    out << "n = " << sampling.creaseSamples << " crease samples, K = " << sampling.gapSamples
        << (options.materialGap ? " material" : "") << " gap samples"
        << (options.apexOnAxis ? ", apex held on the axis" : "") << '\n';
    out << std::left << std::setw(4) << "#" << std::setw(keyNameWidth(project)) << "key frame"
        << std::right << std::setw(13) << "gap before" << std::setw(12) << "gap after"
        << std::setw(11) << "max after" << std::setw(12) << "apex-axis" << std::setw(7) << "iter"
        << std::setw(9) << "ms"
        << "  start / stop\n";
    for (int index : selectedKeyFrames(project, options)) {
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
    const std::string target = projectTarget(options);
    writeProjectFile(target, project);
    out << "wrote " << target << '\n';
    return kOk;
}

// What to export, from --format or else from the output file's extension.
std::string exportFormat(const Options& options) {
    if (options.format) {
        return *options.format;
    }
    std::string extension = std::filesystem::path(*options.output).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const char* known : {".fold", ".obj", ".ply", ".stl", ".gltf", ".glb", ".svg", ".pdf"}) {
        if (extension == known) {
            return extension.substr(1);
        }
    }
    for (const char* video : {".gif", ".mp4", ".mkv", ".webm", ".ogv"}) {
        if (extension == video) {
            return extension == ".gif" ? "gif" : "video";
        }
    }
    if (extension == ".png") {
        throw UsageError(
            "a .png file can be the animation (a numbered sequence) or the metrics "
            "chart: give --format png or --format chart-png");
    }
    if (extension == ".csv") {
        throw UsageError(
            "a .csv file can hold the metrics or the parameters: give --format "
            "metrics-csv or --format parameters-csv");
    }
    throw UsageError("cannot tell the format from '" + *options.output +
                     "': give --format (fold, obj, ply, stl, gltf, glb, svg, pdf, metrics-csv, "
                     "parameters-csv, chart-svg, chart-png)");
}

// The frames a FOLD or mesh export writes: --frame K, --frames all|keys (--all-frames), or
// by default the key frames.
void selectExportFrames(const Project& project, const Options& options, ExportOptions& exported) {
    if (options.allFrames || options.frames) {
        exported.frames = selectedFrames(project, options);
    } else if (options.frame && project.keyFrameAt(findFrame(project, *options.frame)) < 0) {
        exported.frames = {findFrame(project, *options.frame)};
    } else {
        exported.keyFrames = selectedKeyFrames(project, options);
    }
}

// Two numbers "WxH" (sizes of a chart in mm).
std::pair<double, double> parseSize(const std::string& text, const std::string& option) {
    const std::size_t x = text.find('x');
    if (x != std::string::npos) {
        try {
            return {parseLength(text.substr(0, x), option),
                    parseLength(text.substr(x + 1), option)};
        } catch (const UsageError&) {
        }
    }
    throw UsageError(option + " needs WIDTHxHEIGHT, e.g. 160x90 (got '" + text + "')");
}

// QPainter needs a QGuiApplication (fonts); without a display it runs on Qt's offscreen platform.
// Returns the application it created (none when one exists); it must outlive the painting, and
// is destroyed with the returned pointer so that Qt and fontconfig release what they hold.
std::unique_ptr<QGuiApplication> guiApplication() {
    if (QGuiApplication::instance()) {
        return nullptr;
    }
    if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") &&
        qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    // Qt's note that it picked a runtime folder is noise on a command line.
    static const QtMessageHandler previous = qInstallMessageHandler(
        [](QtMsgType type, const QMessageLogContext& context, const QString& message) {
            if (message.startsWith(QLatin1String("QStandardPaths:"))) {
                return;
            }
            if (previous) {
                previous(type, context, message);
            } else {
                std::cerr << message.toStdString() << '\n';
            }
        });
    static int argc = 1;
    static char name[] = "rotafold-cli";
    static char* argv[] = {name, nullptr};
    return std::make_unique<QGuiApplication>(argc, argv);
}

void evaluateAll(const Project& project, const Sampling& sampling, MotionEvaluator& evaluator) {
    MotionEvaluationOptions evaluation;
    evaluation.sampling = sampling;
    evaluator.evaluate(project, evaluation);
}

int exportAnimationCommand(const Project& project, const Sampling& sampling, const Options& options,
                           const std::string& format, const std::filesystem::path& target,
                           std::ostream& out) {
#ifdef ROTAFOLD_HAVE_RENDER
    render::AnimationOptions animation;
    if (options.resolution) {
        const auto [width, height] = parseSize(*options.resolution, "--resolution");
        animation.width = static_cast<int>(width);
        animation.height = static_cast<int>(height);
        if (animation.width != width || animation.height != height) {
            throw UsageError("--resolution takes whole pixels, e.g. 960x720");
        }
    }
    animation.framesPerSecond = options.fps.value_or(animation.framesPerSecond);
    if (options.frame) {
        throw UsageError("an animation shows several frames: use --frames all|keys");
    }
    animation.frames = selectedFrames(project, options);
    const render::AnimationFormat kind = format == "png"   ? render::AnimationFormat::PngSequence
                                         : format == "gif" ? render::AnimationFormat::Gif
                                                           : render::AnimationFormat::Video;
    if (kind == render::AnimationFormat::Video) {
        render::animationFormatFor(target);  // a video container the extension names
    }
    const auto paths = render::exportAnimation(project, kind, target, sampling, animation);
    out << "wrote "
        << (paths.size() == 1 ? paths.front().string()
                              : paths.front().string() + " … " + paths.back().string())
        << " (" << animation.frames.size() << " frames, " << animation.width << " x "
        << animation.height << " pixels, " << animation.framesPerSecond << " fps)\n";
    return kOk;
#else
    (void)project;
    (void)sampling;
    (void)options;
    (void)format;
    (void)target;
    (void)out;
    throw Error(
        "this build of rotafold-cli has no renderer (it was built without VTK): "
        "animations cannot be exported");
#endif
}

int exportCommand(const Options& options, std::ostream& out) {
    if (!options.output) {
        throw UsageError("export needs an output file: -o OUT");
    }
    const std::string format = exportFormat(options);
    const Project project = loadProject(options.file);
    const Sampling sampling = samplingFor(project, options);
    const std::filesystem::path target(*options.output);
    ExportOptions exportOptions;
    exportOptions.sampling = sampling;
    exportOptions.creator = "Rotafold " ROTAFOLD_VERSION;

    if (format == "fold") {
        selectExportFrames(project, options, exportOptions);
        writeTextFileAtomically(target, exportFold(project, exportOptions));
        out << "wrote " << target.string() << " (FOLD 1.2, "
            << exportOptions.frames.size() + exportOptions.keyFrames.size()
            << " folded frame(s))\n";
        return kOk;
    }
    if (format == "obj" || format == "ply" || format == "stl" || format == "gltf" ||
        format == "glb") {
        selectExportFrames(project, options, exportOptions);
        for (const auto& path :
             exportMeshFiles(project, exportOptions, meshFormatFromName(format), target)) {
            out << "wrote " << path.string() << '\n';
        }
        return kOk;
    }
    if (format == "svg" || format == "pdf") {
        if (options.frames || options.allFrames) {
            throw UsageError("a crease pattern shows one frame's rulings: use --frame K");
        }
        PageSetup setup = pageSetupFromName(options.page.value_or("A4"));
        if (options.landscape) {
            std::swap(setup.widthMm, setup.heightMm);
        }
        setup.marginMm = options.margin.value_or(setup.marginMm);
        setup.overlapMm = options.overlap.value_or(setup.overlapMm);
        PrintStyle style;
        const std::string styleName = options.style.value_or("colour");
        if (styleName == "dashes") {
            style.mountainValley = MountainValleyStyle::Dashes;
        } else if (styleName != "colour" && styleName != "color") {
            throw UsageError("--style takes colour or dashes (got '" + styleName + "')");
        }
        // The rulings of --frame K, by default of the last key frame (the folded target).
        if (options.frame) {
            exportOptions.frames = {findFrame(project, *options.frame)};
        } else {
            exportOptions.keyFrames = {static_cast<int>(project.keyFrames.size()) - 1};
        }
        const ExportedFrame frame = collectExportFrames(project, exportOptions).front();
        const auto gui = format == "pdf" ? guiApplication() : nullptr;
        const model::CreasePatternFiles written = model::writeCreasePatternFiles(
            target, project, frame, sampling, setup, style, options.rulings,
            QStringLiteral("Rotafold " ROTAFOLD_VERSION));
        for (const auto& path : written.files) {
            out << "wrote " << path.string() << '\n';
        }
        out << "(" << written.pages << " page(s) of " << written.pageWidthMm << " x "
            << written.pageHeightMm << " mm)\n";
        return kOk;
    }
    if (format == "metrics-csv" || format == "parameters-csv" || format == "chart-svg" ||
        format == "chart-png") {
        if (options.frame || options.frames || options.allFrames) {
            throw UsageError(
                "tables and charts cover every frame of the motion: drop --frame "
                "and --frames");
        }
        MotionEvaluator evaluator;
        evaluateAll(project, sampling, evaluator);
        if (format == "metrics-csv") {
            writeTextFileAtomically(target, metricsCsv(project, evaluator.frames()));
        } else if (format == "parameters-csv") {
            const CreasePattern pattern(project.pattern, sampling.curveSegments);
            writeTextFileAtomically(
                target, parametersCsv(project, evaluator.frames(), pattern.creaseLength()));
        } else {
            const auto [width, height] = parseSize(options.size.value_or("160x90"), "--size");
            const VectorPage chart = metricsChartPage(project, evaluator.frames(), width, height);
            if (format == "chart-svg") {
                writeTextFileAtomically(target,
                                        vectorPageToSvg(chart, project.title + " — metrics"));
            } else {
                const auto gui = guiApplication();
                model::writeVectorPagePng(target, chart, options.dpi.value_or(150.0) / 25.4);
            }
        }
        out << "wrote " << target.string() << " (" << project.motion.frameCount << " frames)\n";
        return kOk;
    }
    if (format == "png" || format == "gif" || format == "video") {
        return exportAnimationCommand(project, sampling, options, format, target, out);
    }
    throw UsageError("unknown export format '" + format +
                     "' (use fold, obj, ply, stl, gltf, glb, svg, pdf, metrics-csv, "
                     "parameters-csv, chart-svg, chart-png, png, gif or video)");
}

}  // namespace

int run(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err) {
    for (const std::string& a : arguments) {
        if (a == "-h" || a == "--help") {
            out << kUsageText;
            return kOk;
        }
        if (a == "--version") {
            out << "rotafold-cli " ROTAFOLD_VERSION "\n";
            return kOk;
        }
    }
    try {
        const Options options = parse(arguments);
        if (options.command == "info") {
            return info(options, out);
        }
        if (options.command == "evaluate") {
            return evaluate(options, out);
        }
        if (options.command == "export") {
            return exportCommand(options, out);
        }
        if (options.command == "add-keyframe") {
            return addKeyFrame(options, out);
        }
        if (options.command == "optimize-motion") {
            return optimizeMotion(options, out);
        }
        if (options.command == "optimize-pose") {
            return optimizePose(options, out);
        }
        throw UsageError("unknown command '" + options.command + "'");
    } catch (const UsageError& error) {
        err << "rotafold-cli: " << error.what() << "\n\n" << kUsageText;
        return kUsage;
    } catch (const Error& error) {
        err << "rotafold-cli: " << error.what() << '\n';
        return kBadInput;
    } catch (const std::exception& error) {
        err << "rotafold-cli: unexpected error: " << error.what() << '\n';
        return kBadInput;
    }
}

}  // namespace rotafold::cli
