#include "rotafold/prototype_files.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "rotafold/bounded_file.h"
#include "rotafold/crease_pattern.h"
#include "rotafold/design_corpus.h"
#include "rotafold/error.h"

namespace rotafold {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;
// The prototype's files are a few hundred bytes; anything much larger is not one.
constexpr std::uintmax_t kMaxPrototypeFileBytes = 1u << 20;
// Imported folds stay this far from 180°, where κ = κ2D / cos α is infinite.
constexpr double kMaxImportedFold = 178.0 * kDegree;
// The prototype's default number of frames (its MAX_FRAME).
constexpr int kPrototypeFrameCount = 41;

// The file's lines with comments ("# …") removed and blank lines kept out, with their numbers.
struct Line {
    int number = 0;
    std::vector<std::string> words;
};

std::vector<Line> tokenise(std::string_view text, const std::string& source) {
    std::vector<Line> lines;
    int number = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        std::string_view line = text.substr(start, end - start);
        ++number;
        start = end + 1;
        if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
            line = line.substr(0, hash);
        }
        Line parsed;
        parsed.number = number;
        std::string word;
        for (char c : line) {
            const bool separator = c == ' ' || c == '\t' || c == ',' || c == '\r';
            if (!separator &&
                (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)) {
                throw FileFormatError(source, "line " + std::to_string(number),
                                      "contains a byte that is not text; this is not a file of "
                                      "the prototype");
            }
            if (separator) {
                if (!word.empty()) {
                    parsed.words.push_back(std::move(word));
                    word.clear();
                }
            } else {
                word += c;
            }
        }
        if (!word.empty()) {
            parsed.words.push_back(std::move(word));
        }
        if (!parsed.words.empty()) {
            lines.push_back(std::move(parsed));
        }
        if (end == text.size()) {
            break;
        }
    }
    return lines;
}

double number(const std::string& word, const Line& line, const std::string& source) {
    std::size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(word, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != word.size() || !std::isfinite(value)) {
        throw FileFormatError(source, "line " + std::to_string(line.number),
                              "\"" + word.substr(0, 40) + "\" is not a finite number");
    }
    return value;
}

int integer(const std::string& word, const Line& line, const std::string& source) {
    const double value = number(word, line, source);
    if (value != std::floor(value) || std::abs(value) > 1e6) {
        throw FileFormatError(source, "line " + std::to_string(line.number),
                              "\"" + word + "\" is not a whole number");
    }
    return static_cast<int>(value);
}

std::string readSmallFile(const std::filesystem::path& path) {
    return readBoundedFile(path, kMaxPrototypeFileBytes,
                           "1 MiB; it is not a file of the prototype");
}

const char* modeName(PrototypeMode mode) {
    switch (mode) {
        case PrototypeMode::CurvatureTorsionFold:
            return "mode 0 (A: 3D curvature, torsion and fold angle given)";
        case PrototypeMode::PatternFoldTorsion:
            return "mode 1 (B: 2D curvature, fold angle and torsion given)";
        case PrototypeMode::PatternCurvature:
            return "mode 2 (C: 2D and 3D curvature given, fold angle derived)";
        case PrototypeMode::Rulings:
            return "mode 3 (R: rulings given)";
    }
    return "an unknown mode";
}

std::string degreesText(double radians) {
    return formatNumber(std::round(radians / kDegree * 100.0) / 100.0) + "°";
}

}  // namespace

PrototypeCurve parsePrototypeCurve(std::string_view text, const std::string& source) {
    const std::vector<Line> lines = tokenise(text, source);
    if (lines.empty()) {
        throw FileFormatError(source, "", "the file is empty");
    }
    const Line& header = lines[0];
    PrototypeCurve curve;
    curve.fileType = integer(header.words[0], header, source);
    switch (curve.fileType) {
        case 1:
        case 3:
        case 4:
            throw FileFormatError(
                source, "line " + std::to_string(header.number),
                "file type " + std::to_string(curve.fileType) +
                    " lists crease points (2D and/or 3D coordinates), which Rotafold does not "
                    "import: open it in the prototype and save it again (\"savelog\" writes "
                    "P.txt in type 10, which Rotafold reads)");
        case 2:
            curve.mode = PrototypeMode::CurvatureTorsionFold;  // the prototype opens it in mode A
            break;
        case 10: {
            if (header.words.size() < 2) {
                throw FileFormatError(source, "line " + std::to_string(header.number),
                                      "file type 10 needs its mode after the type (\"10 1\")");
            }
            const int mode = integer(header.words[1], header, source);
            if (mode < 0 || mode > 3) {
                throw FileFormatError(
                    source, "line " + std::to_string(header.number),
                    "mode " + std::to_string(mode) + " is not one of the prototype's modes 0 to 3");
            }
            curve.mode = static_cast<PrototypeMode>(mode);
            break;
        }
        default:
            throw FileFormatError(source, "line " + std::to_string(header.number),
                                  "file type " + header.words[0].substr(0, 20) +
                                      " is not one of the prototype's (1, 2, 3, 4, 10): this is "
                                      "not a curve-parameter file of the prototype");
    }
    if (curve.mode == PrototypeMode::PatternCurvature || curve.mode == PrototypeMode::Rulings) {
        throw FileFormatError(
            source, "line " + std::to_string(header.number),
            std::string("the file is in ") + modeName(curve.mode) +
                ", which Rotafold does not import: its fold angle column is derived, not given. "
                "Switch the prototype to mode B (2D curvature and fold angle) and save again; "
                "rulings are imported with set-rulings --from RULINGS.txt");
    }
    if (lines.size() < 2) {
        throw FileFormatError(source, "", "the count line is missing");
    }
    const int count = integer(lines[1].words[0], lines[1], source);
    if (count < 2 || count > kPrototypeMaxControlPoints) {
        throw FileFormatError(source, "line " + std::to_string(lines[1].number),
                              "the control point count must be between 2 and " +
                                  std::to_string(kPrototypeMaxControlPoints) + " (got " +
                                  std::to_string(count) + ")");
    }
    if (static_cast<int>(lines.size()) - 2 != count) {
        throw FileFormatError(source, "",
                              "the file announces " + std::to_string(count) +
                                  " control points but has " +
                                  std::to_string(static_cast<int>(lines.size()) - 2) + " rows");
    }
    for (int k = 0; k < count; ++k) {
        const Line& row = lines[2 + k];
        if (row.words.size() != 4) {
            throw FileFormatError(source, "line " + std::to_string(row.number),
                                  "a row needs four numbers (3D curvature, torsion, fold angle, "
                                  "2D curvature); got " +
                                      std::to_string(row.words.size()));
        }
        curve.curvature3d.push_back(number(row.words[0], row, source));
        curve.torsion.push_back(number(row.words[1], row, source));
        const double alpha = number(row.words[2], row, source);
        curve.alpha.push_back(curve.fileType == 2 ? alpha * kDegree : alpha);
        curve.curvature2d.push_back(number(row.words[3], row, source));
        if (std::abs(curve.alpha.back()) > 0.5 * kPi + 1e-6) {
            throw FileFormatError(source, "line " + std::to_string(row.number),
                                  "the fold angle α = " + degreesText(curve.alpha.back()) +
                                      " lies outside the prototype's range -90° … 90°");
        }
    }
    return curve;
}

PrototypePose parsePrototypePose(std::string_view text, const std::string& source) {
    const std::vector<Line> lines = tokenise(text, source);
    auto expectLabel = [&](std::size_t index, const char* label) {
        if (index >= lines.size() || lines[index].words.size() != 1 ||
            lines[index].words[0] != label) {
            throw FileFormatError(
                source,
                index < lines.size() ? "line " + std::to_string(lines[index].number)
                                     : std::string(),
                std::string("expected the line \"") + label + "\" of a pose file (*_m2m3.txt)");
        }
    };
    auto row = [&](std::size_t index, int width) {
        if (index >= lines.size()) {
            throw FileFormatError(source, "", "the file ends inside a matrix");
        }
        const Line& line = lines[index];
        if (static_cast<int>(line.words.size()) != width) {
            throw FileFormatError(source, "line " + std::to_string(line.number),
                                  "a matrix row needs " + std::to_string(width) + " numbers");
        }
        std::vector<double> values;
        for (const std::string& word : line.words) {
            values.push_back(number(word, line, source));
        }
        return values;
    };
    PrototypePose pose;
    expectLabel(0, "m2");
    for (int r = 0; r < 3; ++r) {
        const std::vector<double> values = row(1 + r, 3);
        for (int c = 0; c < 3; ++c) {
            pose.pattern(c, r) = values[c];  // the file's rows are the matrix's columns
        }
    }
    expectLabel(4, "m3");
    for (int r = 0; r < 4; ++r) {
        const std::vector<double> values = row(5 + r, 4);
        for (int c = 0; c < 4; ++c) {
            pose.frame(c, r) = values[c];
        }
    }
    if (lines.size() > 9) {
        throw FileFormatError(source, "line " + std::to_string(lines[9].number),
                              "unexpected text after the m3 matrix");
    }
    return pose;
}

RulingParameters parsePrototypeRulings(std::string_view text, const std::string& source) {
    const std::vector<Line> lines = tokenise(text, source);
    if (lines.size() != 2) {
        throw FileFormatError(source, "",
                              "a ruling file has two lines, the left ruling angles and the right "
                              "ones (got " +
                                  std::to_string(lines.size()) + " lines)");
    }
    RulingParameters rulings;
    for (int side = 0; side < 2; ++side) {
        std::vector<double>& angles = side == 0 ? rulings.leftAngle : rulings.rightAngle;
        for (const std::string& word : lines[side].words) {
            angles.push_back(number(word, lines[side], source));
        }
    }
    if (rulings.leftAngle.size() != rulings.rightAngle.size()) {
        throw FileFormatError(source, "",
                              "the left line has " + std::to_string(rulings.leftAngle.size()) +
                                  " angles and the right line " +
                                  std::to_string(rulings.rightAngle.size()) +
                                  ": both sides need one per control point");
    }
    for (int side = 0; side < 2; ++side) {
        for (double beta : side == 0 ? rulings.leftAngle : rulings.rightAngle) {
            if (!(beta > 0.0 && beta < kPi)) {
                throw FileFormatError(
                    source, "line " + std::to_string(lines[side].number),
                    "ruling angles are radians between 0 and π (got " + formatNumber(beta) + ")");
            }
        }
    }
    return rulings;
}

PrototypeCurve readPrototypeCurve(const std::filesystem::path& path) {
    return parsePrototypeCurve(readSmallFile(path), path.string());
}

PrototypePose readPrototypePose(const std::filesystem::path& path) {
    return parsePrototypePose(readSmallFile(path), path.string());
}

RulingParameters readPrototypeRulings(const std::filesystem::path& path) {
    return parsePrototypeRulings(readSmallFile(path), path.string());
}

PrototypeImport importPrototype(const PrototypeCurve& curve,
                                const std::optional<PrototypePose>& pose, int segments) {
    PrototypeImport result;
    Project& project = result.project;
    const std::size_t count = curve.alpha.size();
    if (count < 2 || curve.torsion.size() != count || curve.curvature2d.size() != count ||
        curve.curvature3d.size() != count) {
        throw InvalidInputError(
            "a prototype curve needs the same number (2 or more) of every "
            "column");
    }

    // The crease: the file's 2D curvature (mode B), or the one the prototype derives from the 3D
    // curvature at each point (mode A: κ2D = κ cos α).
    CreasePatternSpec& spec = project.pattern;
    spec.segmentCount = segments;
    spec.creaseCurvature.clear();
    for (std::size_t j = 0; j < count; ++j) {
        spec.creaseCurvature.push_back(curve.mode == PrototypeMode::PatternFoldTorsion
                                           ? curve.curvature2d[j]
                                           : curve.curvature3d[j] * std::cos(curve.alpha[j]));
    }
    if (curve.mode == PrototypeMode::PatternFoldTorsion) {
        result.notes.push_back(
            "mode B: the 2D curvature, fold angle and torsion columns are "
            "used; the 3D curvature column is derived (κ = κ2D / cos α) and "
            "was not read");
    } else {
        result.notes.push_back(std::string(modeName(curve.mode)) +
                               ": the 2D curvature is derived from the 3D curvature at each "
                               "control point (κ2D = κ cos α, as the prototype does at its "
                               "samples); the file's 2D curvature column was not read");
    }
    // Lay the crease out from the apex so that it ends on the middle of the rim with the
    // prototype's length (195 mm): the boundary creases' length is found for that.
    auto lengthFor = [&](double boundary) {
        CreasePatternSpec trial = spec;
        trial.boundaryLength = boundary;
        trial.creaseStartAngle = creaseStartAngleToRimMiddle(trial);
        spec.creaseStartAngle = trial.creaseStartAngle;
        return CreasePattern(trial).creaseLength();
    };
    // The crease's control values are spread over its own length, so a longer layout also turns
    // it further; layouts that fail (the crease leaves through a boundary crease) are too long.
    // The rim's middle lies Lb·cos(π/N) from the apex: the bracket covers every N.
    double low = 0.6 * kPrototypeCreaseLength,
           high = 1.6 * kPrototypeCreaseLength / std::cos(kPi / segments);
    std::string failure;
    bool found = false;
    for (int i = 0; i < 50 && high - low > 1e-9; ++i) {
        const double middle = 0.5 * (low + high);
        try {
            if (lengthFor(middle) < kPrototypeCreaseLength) {
                low = middle;
            } else {
                high = middle;
            }
            found = true;
        } catch (const GeometryError& error) {
            failure = error.what();
            high = middle;
        }
    }
    try {
        if (!found) {
            throw GeometryError(failure);
        }
        spec.boundaryLength = 0.5 * (low + high);
        const double length = lengthFor(spec.boundaryLength);
        if (std::abs(length - kPrototypeCreaseLength) > 1e-3) {
            throw GeometryError("the longest crease that stays inside is " +
                                formatNumber(std::round(length * 10.0) / 10.0) + " mm");
        }
    } catch (const GeometryError& error) {
        throw GeometryError("the prototype's crease cannot be laid out in a segment of " +
                            std::to_string(segments) + " (" +
                            formatNumber(std::round(3600.0 / segments) / 10.0) +
                            "° wide) from the apex to the middle of the rim: " + error.what() +
                            (segments > 3 ? "; a crease that turns this much needs fewer, wider "
                                            "segments"
                                          : ""));
    }
    spec.validate();
    result.notes.push_back(
        "laid out for " + std::to_string(segments) +
        " segments: the crease runs from the apex to the middle of the rim (start angle " +
        degreesText(spec.creaseStartAngle) + "), straight boundary creases of " +
        formatNumber(std::round(spec.boundaryLength * 100.0) / 100.0) +
        " mm, crease length 195 mm as in the prototype (40 samples 5 mm apart)");
    if (pose) {
        const Eigen::Vector2d t = pose->pattern.col(0).head<2>();
        result.notes.push_back(
            "the prototype placed the crease at (" + formatNumber(pose->pattern(0, 2)) + ", " +
            formatNumber(pose->pattern(1, 2)) + ") with direction " +
            degreesText(std::atan2(t.y(), t.x())) +
            " on its own sheet (m2); Rotafold's rotationally symmetric layout replaces it");
    }

    // Key frames: flat, and the file's state at the end of the prototype's 41 frames.
    project.title = "Imported from the research prototype";
    project.motion.frameCount = kPrototypeFrameCount;
    const KeyFrame flat = flatKeyFrame(count);
    KeyFrame state;
    state.name = "prototype";
    state.frame = kPrototypeFrameCount - 1;
    state.fold.foldAngle.clear();
    state.fold.torsion.clear();
    std::vector<std::string> clamped;
    for (std::size_t j = 0; j < count; ++j) {
        double rho = 2.0 * curve.alpha[j];
        if (std::abs(rho) > kMaxImportedFold) {
            clamped.push_back(std::to_string(j + 1) + " (" + degreesText(rho) + ")");
            rho = std::copysign(kMaxImportedFold, rho);
        }
        state.fold.foldAngle.push_back(rho);
        state.fold.torsion.push_back(std::clamp(curve.torsion[j], -1.0, 1.0));
    }
    if (!clamped.empty()) {
        std::string list;
        for (const std::string& c : clamped) {
            list += (list.empty() ? "" : ", ") + c;
        }
        result.notes.push_back(
            "fold angles of 180° have an infinite 3D curvature (κ = κ2D / cos "
            "α); control values " +
            list + " were set to 178°");
    }
    state.fold.validate();
    if (pose) {
        // The prototype's m3 is the 3D frame (T, N, B) of the crease's first point; Rotafold's
        // segment has the frame Rz(θ0) there before its pose, so R = M3 · Rz(θ0)ᵀ.
        const Eigen::Matrix3d frame = pose->frame.topLeftCorner<3, 3>();
        const Eigen::JacobiSVD<Eigen::Matrix3d> svd(frame,
                                                    Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();
        if (rotation.determinant() < 0.0 || (rotation - frame).norm() > 1e-3) {
            throw InvalidInputError(
                "the pose file's m3 is not a rotation (its T, N, B must be "
                "orthonormal and right-handed)");
        }
        const Eigen::Matrix3d start =
            Eigen::AngleAxisd(spec.creaseStartAngle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        state.pose.rotation = Eigen::Quaterniond(rotation * start.transpose()).normalized();
        state.pose.translation = pose->frame.block<3, 1>(0, 3);
        result.notes.push_back("the final state's pose is the prototype's (m3)");
    } else {
        result.notes.push_back(
            "no pose file: the final state's pose is the identity; "
            "optimise it to close the gaps");
    }
    project.keyFrames = {flat, state};
    project.validate();
    return result;
}

}  // namespace rotafold
