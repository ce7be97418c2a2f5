// rotafold-cli rulings FILE and set-rulings FILE: a frame's ruling angles, and a frame designed by
// its rulings (MATH.md §1.9).
#include <iomanip>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>
#include <sstream>

#include "cli/common.h"
#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/project_file.h"
#include "rotafold/prototype_files.h"
#include "rotafold/ruling_edit.h"

namespace rotafold::cli {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// "A1,...,An" as numbers; a UsageError naming the option for anything else.
std::vector<double> angleList(const std::string& text, const std::string& option, double unit) {
    std::vector<double> values;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        std::size_t used = 0;
        double value = 0.0;
        try {
            value = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        while (used < item.size() && item[used] == ' ') {
            ++used;
        }
        if (item.empty() || used != item.size() || !std::isfinite(value)) {
            throw UsageError(option + " takes comma-separated numbers (got \"" + item + "\")");
        }
        values.push_back(value * unit);
    }
    if (values.empty()) {
        throw UsageError(option + " needs at least one angle");
    }
    return values;
}

struct FrameRulings {
    int frame = 0;
    int keyIndex = -1;
    RulingParameters shown;                  // of the frame's fold
    std::optional<RulingParameters> design;  // of a key frame designed by its rulings
};

FrameRulings rulingsOf(const Project& project, int frame) {
    FrameRulings result;
    result.frame = frame;
    result.keyIndex = project.keyFrameAt(frame);
    if (result.keyIndex >= 0 && project.keyFrames[result.keyIndex].rulings) {
        result.design = project.keyFrames[result.keyIndex].rulings;
    }
    const int count = result.design ? static_cast<int>(result.design->leftAngle.size())
                                    : project.rulingControlCount();
    result.shown = frameRulings(project, frame, count);
    return result;
}

double worstDeviation(const FrameRulings& r) {
    double worst = 0.0;
    for (std::size_t i = 0; r.design && i < r.design->leftAngle.size(); ++i) {
        worst = std::max({worst, std::abs(r.shown.leftAngle[i] - r.design->leftAngle[i]),
                          std::abs(r.shown.rightAngle[i] - r.design->rightAngle[i])});
    }
    return worst;
}

}  // namespace

int rulings(const Arguments& arguments, std::ostream& out) {
    const Project project = loadProject(arguments.file());
    std::vector<int> frames;
    if (arguments.text(Option::Frame)) {
        frames.push_back(findFrame(project, *arguments.text(Option::Frame)));
    } else {
        for (const KeyFrame& key : project.keyFrames) {
            frames.push_back(key.frame);
        }
    }
    const double length = CreasePattern(project.pattern).creaseLength();
    if (arguments.flag(Option::Json)) {
        nlohmann::json list = nlohmann::json::array();
        for (int frame : frames) {
            const FrameRulings r = rulingsOf(project, frame);
            std::vector<double> arcLength;
            for (std::size_t i = 0; i < r.shown.leftAngle.size(); ++i) {
                arcLength.push_back(rulingControlArcLength(
                    static_cast<int>(i), static_cast<int>(r.shown.leftAngle.size()), length));
            }
            nlohmann::json entry{
                {"frame", frame},
                {"key_frame", r.keyIndex >= 0 ? nlohmann::json(r.keyIndex) : nlohmann::json()},
                {"name", r.keyIndex >= 0 ? project.keyFrames[r.keyIndex].name : ""},
                {"designed_by_rulings", r.design.has_value()},
                {"arc_length_mm", arcLength},
                {"left_rad", r.shown.leftAngle},
                {"right_rad", r.shown.rightAngle},
                {"fold_angle_at_start_rad", r.shown.foldAngleAtStart}};
            if (r.design) {
                entry["design"] = {{"left_rad", r.design->leftAngle},
                                   {"right_rad", r.design->rightAngle},
                                   {"fold_angle_at_start_rad", r.design->foldAngleAtStart}};
                entry["worst_deviation_rad"] = worstDeviation(r);
            }
            list.push_back(std::move(entry));
        }
        out << nlohmann::json{{"frames", list}}.dump(2) << '\n';
        return kOk;
    }
    for (int frame : frames) {
        const FrameRulings r = rulingsOf(project, frame);
        out << "frame " << frame;
        if (r.keyIndex >= 0) {
            out << " (key frame " << r.keyIndex << " '" << project.keyFrames[r.keyIndex].name << "'"
                << (r.design ? ", designed by its rulings" : "") << ")";
        } else {
            out << " (interpolated)";
        }
        out << ": fold at the crease start " << std::fixed << std::setprecision(3)
            << r.shown.foldAngleAtStart / kDegree << "°\n";
        out << std::setw(4) << "#" << std::setw(10) << "s [mm]" << std::setw(11) << "left [°]"
            << std::setw(11) << "right [°]";
        if (r.design) {
            out << std::setw(13) << "design left" << std::setw(13) << "design right";
        }
        out << '\n';
        for (std::size_t i = 0; i < r.shown.leftAngle.size(); ++i) {
            out << std::setw(4) << i + 1 << std::setw(10) << std::setprecision(2)
                << rulingControlArcLength(static_cast<int>(i),
                                          static_cast<int>(r.shown.leftAngle.size()), length)
                << std::setprecision(4) << std::setw(11) << r.shown.leftAngle[i] / kDegree
                << std::setw(11) << r.shown.rightAngle[i] / kDegree;
            if (r.design) {
                out << std::setw(13) << r.design->leftAngle[i] / kDegree << std::setw(13)
                    << r.design->rightAngle[i] / kDegree;
            }
            out << '\n';
        }
        if (r.design) {
            out << "the fold meets the design within " << std::setprecision(4)
                << worstDeviation(r) / kDegree << "°\n";
        }
        out << std::defaultfloat << std::setprecision(6);
    }
    return kOk;
}

int setRulings(const Arguments& arguments, std::ostream& out) {
    if (!arguments.text(Option::Frame)) {
        throw UsageError("set-rulings needs the frame: --frame K");
    }
    const bool given = arguments.has(Option::Left) || arguments.has(Option::Right);
    if (given == arguments.has(Option::From)) {
        throw UsageError("set-rulings needs either --left and --right or --from RULINGS.txt");
    }
    if (given && !(arguments.has(Option::Left) && arguments.has(Option::Right))) {
        throw UsageError("set-rulings needs both --left and --right");
    }
    if (arguments.has(Option::From) && arguments.flag(Option::Degrees)) {
        throw UsageError("--degrees applies to --left and --right; ruling files are in radians");
    }
    Project project = loadProject(arguments.file());
    const int frame = findFrame(project, *arguments.text(Option::Frame));
    RulingParameters design;
    if (given) {
        const double unit = arguments.flag(Option::Degrees) ? kDegree : 1.0;
        design.leftAngle = angleList(*arguments.text(Option::Left), "--left", unit);
        design.rightAngle = angleList(*arguments.text(Option::Right), "--right", unit);
        if (design.leftAngle.size() != design.rightAngle.size()) {
            throw UsageError("--left has " + std::to_string(design.leftAngle.size()) +
                             " angles and --right " + std::to_string(design.rightAngle.size()) +
                             ": give one per ruling control point on both sides");
        }
    } else {
        design = readPrototypeRulings(*arguments.text(Option::From));
    }
    // Validity is judged at the export sampling (MATH.md §2.5).
    const RulingEdit edit = designFrameByRulings(project, frame, design, project.exportSampling);
    applyRulingEdit(project, edit);

    const SegmentBuilder builder = makeBuilder(project, project.exportSampling);
    CollisionOptions collisions;
    collisions.contactTolerance = std::max(project.motion.paperThickness, 1e-6);
    const FrameEvaluation evaluation = evaluateKeyFrame(builder, project, edit.index, collisions);
    out << "frame " << frame << (edit.inserted ? " is now key frame " : " is key frame ")
        << edit.index << " ('" << edit.key.name << "'), designed by " << design.leftAngle.size()
        << " ruling control points a side\n"
        << std::fixed << std::setprecision(4) << "the fold meets the rulings within "
        << edit.fit.worstDeviation / kDegree << "° (worst: " << describeHandle(edit.fit.worstHandle)
        << ")\n";
    if (edit.fit.worstDeviation > kDegree) {
        out << "(the key frames' " << edit.key.fold.foldAngle.size()
            << " fold control values cannot make every one of these rulings; the fold is the "
               "nearest that can)\n";
    }
    out << "fold angle [°]:";
    for (double rho : edit.key.fold.foldAngle) {
        out << ' ' << rho / kDegree;
    }
    out << "\ntorsion [1/mm]:" << std::setprecision(6);
    for (double tau : edit.key.fold.torsion) {
        out << ' ' << tau;
    }
    out << std::setprecision(4) << "\nat n = " << project.exportSampling.creaseSamples
        << ": flatness " << std::scientific << std::setprecision(2)
        << evaluation.metrics.flatnessMax << " mm, isometry " << evaluation.metrics.isometryMax
        << " mm, " << std::defaultfloat << evaluation.metrics.rulingCrossingCount()
        << " ruling crossings, gap " << std::fixed << std::setprecision(3) << evaluation.gap.mean
        << " mm (max " << evaluation.gap.max << ") with the key frame's "
        << "pose, " << evaluation.collisions.modelPairCount << " colliding face pairs\n"
        << std::defaultfloat << std::setprecision(6);
    const std::string target = projectTarget(arguments);
    writeProjectFile(target, project);
    out << "wrote " << target << '\n';
    return kOk;
}

}  // namespace rotafold::cli
