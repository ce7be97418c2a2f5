#include "rotafold/project_file.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rotafold/atomic_file.h"
#include "rotafold/bounded_file.h"
#include "rotafold/error.h"
#include "rotafold/ruling_design.h"

namespace rotafold {

namespace {

using nlohmann::json;

constexpr const char* kFormatName = "rotafold-project";

// Reads typed fields and names the offending one (as a JSON pointer) in every error.
class FieldReader {
public:
    explicit FieldReader(std::string source) : m_source(std::move(source)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& message) const {
        throw FileFormatError(m_source, path, message);
    }

    const json& member(const json& object, const std::string& path, const char* key) const {
        if (!object.is_object()) {
            fail(path, "must be a JSON object");
        }
        const auto it = object.find(key);
        if (it == object.end()) {
            fail(path + "/" + key, "is missing");
        }
        return *it;
    }

    const json* optionalMember(const json& object, const char* key) const {
        const auto it = object.find(key);
        return it == object.end() ? nullptr : &*it;
    }

    double number(const json& value, const std::string& path) const {
        if (!value.is_number()) {
            fail(path, "must be a number (got " + std::string(value.type_name()) + ")");
        }
        const double x = value.get<double>();
        if (!std::isfinite(x)) {
            fail(path, "must be a finite number");
        }
        return x;
    }

    int integer(const json& value, const std::string& path) const {
        if (!value.is_number_integer()) {
            fail(path, "must be an integer (got " + std::string(value.type_name()) + ")");
        }
        const auto x = value.get<std::int64_t>();
        if (x < -1000000000 || x > 1000000000) {
            fail(path, "is out of range");
        }
        return static_cast<int>(x);
    }

    std::string string(const json& value, const std::string& path) const {
        if (!value.is_string()) {
            fail(path, "must be a string (got " + std::string(value.type_name()) + ")");
        }
        return value.get<std::string>();
    }

    std::vector<double> numbers(const json& value, const std::string& path, std::size_t minCount,
                                std::size_t maxCount) const {
        if (!value.is_array()) {
            fail(path, "must be an array of numbers (got " + std::string(value.type_name()) + ")");
        }
        if (value.size() < minCount || value.size() > maxCount) {
            fail(path, "must have between " + std::to_string(minCount) + " and " +
                           std::to_string(maxCount) + " entries (got " +
                           std::to_string(value.size()) + ")");
        }
        std::vector<double> result;
        result.reserve(value.size());
        for (std::size_t k = 0; k < value.size(); ++k) {
            result.push_back(number(value[k], path + "/" + std::to_string(k)));
        }
        return result;
    }

    // Runs a validation and reports its message against `path`.
    template <class F>
    void check(const std::string& path, F&& validation) const {
        try {
            validation();
        } catch (const InvalidInputError& error) {
            fail(path, error.what());
        }
    }

private:
    std::string m_source;
};

Sampling readSampling(const FieldReader& reader, const json& object, const std::string& path,
                      Sampling sampling) {
    if (!object.is_object()) {
        reader.fail(path, "must be a JSON object");
    }
    if (const json* v = reader.optionalMember(object, "crease_samples")) {
        sampling.creaseSamples = reader.integer(*v, path + "/crease_samples");
    }
    if (const json* v = reader.optionalMember(object, "integrator_substeps")) {
        sampling.integratorSubsteps = reader.integer(*v, path + "/integrator_substeps");
    }
    if (const json* v = reader.optionalMember(object, "gap_samples")) {
        sampling.gapSamples = reader.integer(*v, path + "/gap_samples");
    }
    if (const json* v = reader.optionalMember(object, "curve_segments")) {
        sampling.curveSegments = reader.integer(*v, path + "/curve_segments");
    }
    reader.check(path, [&] { sampling.validate(); });
    return sampling;
}

// Written with ordered_json: fields stay in the documented order, format and version first.
nlohmann::ordered_json writeSampling(const Sampling& sampling) {
    return nlohmann::ordered_json{{"crease_samples", sampling.creaseSamples},
                                  {"integrator_substeps", sampling.integratorSubsteps},
                                  {"gap_samples", sampling.gapSamples},
                                  {"curve_segments", sampling.curveSegments}};
}

SegmentPose readPose(const FieldReader& reader, const json& object, const std::string& path) {
    const std::vector<double> q =
        reader.numbers(reader.member(object, path, "rotation_wxyz"), path + "/rotation_wxyz", 4, 4);
    const std::vector<double> t = reader.numbers(reader.member(object, path, "translation_mm"),
                                                 path + "/translation_mm", 3, 3);
    SegmentPose pose;
    pose.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    const double norm2 = pose.rotation.squaredNorm();
    if (std::abs(norm2 - 1.0) > 1e-3) {
        reader.fail(path + "/rotation_wxyz", "must be a unit quaternion (its length is " +
                                                 std::to_string(std::sqrt(norm2)) + ")");
    }
    // Normalise only what is visibly off, so that written files read back bit for bit.
    if (std::abs(norm2 - 1.0) > 1e-12) {
        pose.rotation.normalize();
    }
    pose.translation = Eigen::Vector3d(t[0], t[1], t[2]);
    return pose;
}

// Version 1 placed key frames at times (0 = flat … 1 = final) in a motion without a frame count.
// They become frames of the smallest motion with at least the prototype's 41 frames on which
// every key lands exactly (or, failing that, 1001 frames, rounded).
void migrateTimesToFrames(const FieldReader& reader, const std::vector<double>& times,
                          Project& project) {
    const double first = times.front(), last = times.back();
    const double span = last - first;
    auto normalised = [&](double t) {
        // Times in [0, 1] keep their meaning; other ranges are mapped onto it.
        if (first >= 0.0 && last <= 1.0) {
            return t;
        }
        return span > 0.0 ? (t - first) / span : 0.0;
    };
    for (int frameCount : {41, 61, 81, 101, 121, 161, 201, 401, 1001}) {
        bool exact = true;
        for (double t : times) {
            const double x = normalised(t) * (frameCount - 1);
            exact = exact && std::abs(x - std::round(x)) < 1e-6;
        }
        if (exact || frameCount == 1001) {
            project.motion.frameCount = frameCount;
            break;
        }
    }
    for (std::size_t k = 0; k < times.size(); ++k) {
        const int frame =
            static_cast<int>(std::lround(normalised(times[k]) * (project.motion.frameCount - 1)));
        if (k > 0 && frame <= project.keyFrames[k - 1].frame) {
            reader.fail("/key_frames/" + std::to_string(k) + "/time",
                        "is too close to the previous key frame to become a frame of a " +
                            std::to_string(project.motion.frameCount) + "-frame motion");
        }
        project.keyFrames[k].frame = frame;
    }
    // Version 1 allowed a constant (one value) next to a profile; a motion interpolates per
    // control point, so constants are spread over the others' control points.
    auto spread = [&](std::vector<double> FoldParameters::*field, const char* name) {
        std::size_t count = 1;
        for (const KeyFrame& key : project.keyFrames) {
            count = std::max(count, (key.fold.*field).size());
        }
        for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
            std::vector<double>& values = project.keyFrames[k].fold.*field;
            if (values.size() == 1) {
                values.assign(count, values[0]);
            } else if (values.size() != count) {
                reader.fail("/key_frames/" + std::to_string(k) + "/" + name,
                            "has " + std::to_string(values.size()) +
                                " control values where "
                                "another key frame has " +
                                std::to_string(count) +
                                "; all key frames need the same control points");
            }
        }
    };
    spread(&FoldParameters::foldAngle, "fold_angle_rad");
    spread(&FoldParameters::torsion, "torsion_per_mm");
}

MotionSettings readMotion(const FieldReader& reader, const json& object) {
    const std::string path = "/motion";
    MotionSettings motion;
    if (!object.is_object()) {
        reader.fail(path, "must be a JSON object");
    }
    motion.frameCount =
        reader.integer(reader.member(object, path, "frame_count"), path + "/frame_count");
    if (motion.frameCount < 1 || motion.frameCount > kMaxFrameCount) {
        reader.fail(path + "/frame_count", "must be between 1 and " +
                                               std::to_string(kMaxFrameCount) + " (got " +
                                               std::to_string(motion.frameCount) + ")");
    }
    if (const json* v = reader.optionalMember(object, "interpolation")) {
        const std::string name = reader.string(*v, path + "/interpolation");
        reader.check(path + "/interpolation",
                     [&] { motion.interpolation = interpolationFromName(name); });
    }
    if (const json* v = reader.optionalMember(object, "optimise_pose_every_frame")) {
        if (!v->is_boolean()) {
            reader.fail(path + "/optimise_pose_every_frame",
                        "must be true or false (got " + std::string(v->type_name()) + ")");
        }
        motion.optimisePoseEveryFrame = v->get<bool>();
    }
    if (const json* v = reader.optionalMember(object, "paper_thickness_mm")) {
        motion.paperThickness = reader.number(*v, path + "/paper_thickness_mm");
        if (!(motion.paperThickness >= 0.0 && motion.paperThickness <= kMaxPaperThickness)) {
            reader.fail(path + "/paper_thickness_mm",
                        "must be between 0 and " + formatNumber(kMaxPaperThickness) + " mm (got " +
                            formatNumber(motion.paperThickness) + ")");
        }
    }
    return motion;
}

// A key frame designed by its rulings (version 3): the design, read and checked.
RulingParameters readRulingDesign(const FieldReader& reader, const json& object,
                                  const std::string& path) {
    RulingParameters design;
    const auto count = static_cast<std::size_t>(kMaxRulingControlPoints);
    design.leftAngle =
        reader.numbers(reader.member(object, path, "left_rad"), path + "/left_rad", 1, count);
    design.rightAngle =
        reader.numbers(reader.member(object, path, "right_rad"), path + "/right_rad", 1, count);
    design.foldAngleAtStart = reader.number(reader.member(object, path, "fold_angle_at_start_rad"),
                                            path + "/fold_angle_at_start_rad");
    reader.check(path, [&] { validateRulingDesign(design); });
    return design;
}

// How far a fold's rulings are from a design: the fit's objective, unweighted.
double designCost(const CreasePattern& pattern, const RulingParameters& design,
                  const FoldParameters& fold) {
    const RulingParameters shown =
        rulingsOfFold(pattern, fold, static_cast<int>(design.leftAngle.size()));
    double cost = 0.0;
    for (std::size_t i = 0; i < design.leftAngle.size(); ++i) {
        cost += std::pow(shown.leftAngle[i] - design.leftAngle[i], 2) +
                std::pow(shown.rightAngle[i] - design.rightAngle[i], 2);
    }
    return cost;
}

// The fold of a key frame designed by its rulings is derived from them (MATH.md §1.9). The file
// also holds the fold the design gave when it was saved: when it meets the design as well as the
// fit does (the rulings were not edited by hand), it is kept bit for bit, so that a project reads
// back exactly — a fit restarted from its own result may still creep by round-off where the
// design cannot be met exactly.
void deriveFoldsFromRulings(const FieldReader& reader, Project& project) {
    std::optional<CreasePattern> pattern;
    for (std::size_t k = 0; k < project.keyFrames.size(); ++k) {
        KeyFrame& key = project.keyFrames[k];
        if (!key.rulings) {
            continue;
        }
        const std::string path = "/key_frames/" + std::to_string(k) + "/rulings";
        if (!pattern) {
            try {
                pattern.emplace(project.pattern);
            } catch (const Error& error) {
                reader.fail("/pattern", error.what());
            }
        }
        try {
            const RulingFit fit = fitFoldToRulings(*pattern, *key.rulings, key.fold);
            const bool anchored = key.fold.foldAngle[0] == key.rulings->foldAngleAtStart;
            const double stored = designCost(*pattern, *key.rulings, key.fold);
            const double fitted = designCost(*pattern, *key.rulings, fit.fold);
            if (!anchored || stored > fitted * (1.0 + 1e-6) + 1e-24) {
                key.fold = fit.fold;
            }
        } catch (const Error& error) {
            reader.fail(path, error.what());
        }
    }
}

Project readProject(const FieldReader& reader, const json& root, int version) {
    Project project;
    if (const json* title = reader.optionalMember(root, "title")) {
        project.title = reader.string(*title, "/title");
    }
    const json& pattern = reader.member(root, "", "pattern");
    CreasePatternSpec& spec = project.pattern;
    spec.segmentCount =
        reader.integer(reader.member(pattern, "/pattern", "segments"), "/pattern/segments");
    spec.boundaryLength = reader.number(reader.member(pattern, "/pattern", "boundary_length_mm"),
                                        "/pattern/boundary_length_mm");
    spec.boundaryCurvature =
        reader.number(reader.member(pattern, "/pattern", "boundary_curvature_per_mm"),
                      "/pattern/boundary_curvature_per_mm");
    const std::string rim =
        reader.string(reader.member(pattern, "/pattern", "rim"), "/pattern/rim");
    if (rim == "straight") {
        spec.rim = RimShape::Straight;
    } else if (rim == "arc") {
        spec.rim = RimShape::Arc;
    } else {
        reader.fail("/pattern/rim", "must be \"straight\" or \"arc\" (got \"" + rim + "\")");
    }
    const json& crease = reader.member(pattern, "/pattern", "crease");
    spec.creaseStartAngle =
        reader.number(reader.member(crease, "/pattern/crease", "start_angle_rad"),
                      "/pattern/crease/start_angle_rad");
    spec.creaseCurvature =
        reader.numbers(reader.member(crease, "/pattern/crease", "curvature_per_mm"),
                       "/pattern/crease/curvature_per_mm", 1, 1000);
    reader.check("/pattern", [&] { spec.validate(); });

    if (const json* sampling = reader.optionalMember(root, "sampling")) {
        if (const json* edit = reader.optionalMember(*sampling, "edit")) {
            project.editSampling = readSampling(reader, *edit, "/sampling/edit", editingSampling());
        }
        if (const json* out = reader.optionalMember(*sampling, "export")) {
            project.exportSampling =
                readSampling(reader, *out, "/sampling/export", exportSampling());
        }
    }
    if (version >= 2) {
        project.motion = readMotion(reader, reader.member(root, "", "motion"));
    }
    if (const json* v =
            version >= 3 ? reader.optionalMember(root, "ruling_control_points") : nullptr) {
        project.rulingControlPoints = reader.integer(*v, "/ruling_control_points");
        if (project.rulingControlPoints < 1 ||
            project.rulingControlPoints > kMaxRulingControlPoints) {
            reader.fail("/ruling_control_points",
                        "must be between 1 and " + std::to_string(kMaxRulingControlPoints) +
                            " (got " + std::to_string(project.rulingControlPoints) + ")");
        }
    }

    const json& keys = reader.member(root, "", "key_frames");
    if (!keys.is_array() || keys.empty()) {
        reader.fail("/key_frames", "must be a non-empty array of key frames");
    }
    if (keys.size() > static_cast<std::size_t>(kMaxFrameCount)) {
        reader.fail("/key_frames", "has more key frames than a motion can have frames");
    }
    std::vector<double> times;  // version 1
    for (std::size_t k = 0; k < keys.size(); ++k) {
        const std::string path = "/key_frames/" + std::to_string(k);
        const json& key = keys[k];
        KeyFrame frame;
        if (const json* name = reader.optionalMember(key, "name")) {
            frame.name = reader.string(*name, path + "/name");
        }
        if (version == 1) {
            times.push_back(reader.number(reader.member(key, path, "time"), path + "/time"));
            if (k > 0 && !(times[k] > times[k - 1])) {
                reader.fail(path + "/time", "key frame times must increase strictly");
            }
        } else {
            frame.frame = reader.integer(reader.member(key, path, "frame"), path + "/frame");
            if (frame.frame < 0 || frame.frame >= project.motion.frameCount) {
                reader.fail(path + "/frame", "must be a frame of the motion, 0 to " +
                                                 std::to_string(project.motion.frameCount - 1) +
                                                 " (got " + std::to_string(frame.frame) + ")");
            }
            if (k > 0 && !(frame.frame > project.keyFrames.back().frame)) {
                reader.fail(path + "/frame", "key frames must be at strictly increasing frames");
            }
        }
        frame.fold.foldAngle = reader.numbers(reader.member(key, path, "fold_angle_rad"),
                                              path + "/fold_angle_rad", 1, 1000);
        frame.fold.torsion = reader.numbers(reader.member(key, path, "torsion_per_mm"),
                                            path + "/torsion_per_mm", 1, 1000);
        reader.check(path, [&] { frame.fold.validate(); });
        frame.pose = readPose(reader, reader.member(key, path, "pose"), path + "/pose");
        if (const json* rulings = version >= 3 ? reader.optionalMember(key, "rulings") : nullptr) {
            frame.rulings = readRulingDesign(reader, *rulings, path + "/rulings");
        }
        project.keyFrames.push_back(std::move(frame));
    }
    if (version == 1) {
        migrateTimesToFrames(reader, times, project);
    }
    reader.check("/key_frames", [&] { project.validate(); });
    deriveFoldsFromRulings(reader, project);
    return project;
}

// 1-based line and column of a byte offset, for parse errors.
std::string lineAndColumn(std::string_view text, std::size_t offset) {
    std::size_t line = 1, column = 1;
    for (std::size_t k = 0; k < offset && k < text.size(); ++k) {
        if (text[k] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

Project parseProject(std::string_view text, const std::string& sourceName) {
    const FieldReader reader(sourceName);
    if (text.size() > kMaxProjectFileBytes) {
        reader.fail("", "the file is larger than 64 MiB; it is not a Rotafold project");
    }
    json root;
    try {
        root = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& error) {
        std::string message = error.what();
        const auto colon = message.rfind(": ");
        if (colon != std::string::npos) {
            message = message.substr(colon + 2);
        }
        reader.fail("", "not valid JSON at " +
                            lineAndColumn(text, error.byte > 0 ? error.byte - 1 : 0) + " (" +
                            message + ")");
    } catch (const json::exception& error) {
        // e.g. out_of_range 406: a number too large for a double ("1e999").
        std::string message = error.what();
        const auto bracket = message.find("] ");
        reader.fail("", "not a usable JSON file (" +
                            (bracket == std::string::npos ? message : message.substr(bracket + 2)) +
                            ")");
    }
    if (!root.is_object()) {
        reader.fail("", "the top level must be a JSON object");
    }
    const std::string format = reader.string(reader.member(root, "", "format"), "/format");
    if (format != kFormatName) {
        reader.fail("/format", "must be \"" + std::string(kFormatName) + "\" (got \"" + format +
                                   "\"); this is not a Rotafold project");
    }
    const int version = reader.integer(reader.member(root, "", "version"), "/version");
    if (version < 1 || version > kProjectFormatVersion) {
        reader.fail(
            "/version",
            "format version " + std::to_string(version) +
                " is not supported; this build of Rotafold reads versions 1 to " +
                std::to_string(kProjectFormatVersion) +
                (version > kProjectFormatVersion ? " (the file is from a newer Rotafold)" : ""));
    }
    return readProject(reader, root, version);
}

std::string serializeProject(const Project& project) {
    nlohmann::ordered_json keys = nlohmann::ordered_json::array();
    for (const KeyFrame& key : project.keyFrames) {
        const Eigen::Quaterniond& q = key.pose.rotation;
        nlohmann::ordered_json entry{
            {"name", key.name},
            {"frame", key.frame},
            {"fold_angle_rad", key.fold.foldAngle},
            {"torsion_per_mm", key.fold.torsion},
            {"pose", nlohmann::ordered_json{{"rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                                            {"translation_mm",
                                             {key.pose.translation.x(), key.pose.translation.y(),
                                              key.pose.translation.z()}}}}};
        if (key.rulings) {
            entry["rulings"] =
                nlohmann::ordered_json{{"left_rad", key.rulings->leftAngle},
                                       {"right_rad", key.rulings->rightAngle},
                                       {"fold_angle_at_start_rad", key.rulings->foldAngleAtStart}};
        }
        keys.push_back(std::move(entry));
    }
    const CreasePatternSpec& spec = project.pattern;
    nlohmann::ordered_json document{
        {"format", kFormatName},
        {"version", kProjectFormatVersion},
        {"title", project.title},
        {"pattern",
         nlohmann::ordered_json{
             {"segments", spec.segmentCount},
             {"boundary_length_mm", spec.boundaryLength},
             {"boundary_curvature_per_mm", spec.boundaryCurvature},
             {"rim", spec.rim == RimShape::Arc ? "arc" : "straight"},
             {"crease", nlohmann::ordered_json{{"start_angle_rad", spec.creaseStartAngle},
                                               {"curvature_per_mm", spec.creaseCurvature}}}}},
        {"sampling", nlohmann::ordered_json{{"edit", writeSampling(project.editSampling)},
                                            {"export", writeSampling(project.exportSampling)}}},
        {"motion", nlohmann::ordered_json{
                       {"frame_count", project.motion.frameCount},
                       {"interpolation", interpolationName(project.motion.interpolation)},
                       {"optimise_pose_every_frame", project.motion.optimisePoseEveryFrame},
                       {"paper_thickness_mm", project.motion.paperThickness}}}};
    if (project.rulingControlPoints > 0) {
        document["ruling_control_points"] = project.rulingControlPoints;
    }
    document["key_frames"] = std::move(keys);
    return document.dump(2) + "\n";
}

Project readProjectFile(const std::filesystem::path& path) {
    return parseProject(
        readBoundedFile(path, kMaxProjectFileBytes, "64 MiB; it is not a Rotafold project"),
        path.string());
}

void writeProjectFile(const std::filesystem::path& path, const Project& project,
                      const WriteFaultInjector& fault) {
    project.validate();
    writeFileAtomically(path, serializeProject(project), fault);
}

}  // namespace rotafold
