#pragma once
// The research prototype's text files (yukakohno/CurvedFold), read and turned into a Rotafold
// project: its curve-parameter file (P*.txt), its pose file (*_m2m3.txt) and its ruling files.
// docs/user-guide/12-file-format.md says what each column means and how it is mapped.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rotafold/fold_parameters.h"
#include "rotafold/project.h"

namespace rotafold {

// Which quantities a curve-parameter file gives and which the prototype derives from them.
enum class PrototypeMode {
    CurvatureTorsionFold = 0,  // "A": 3D curvature, torsion, fold → 2D curvature derived
    PatternFoldTorsion = 1,    // "B": 2D curvature, fold, torsion → 3D curvature derived
    PatternCurvature = 2,      // "C": 2D and 3D curvature, torsion → fold derived
    Rulings = 3,               // "R": rulings and one fold angle → fold and torsion derived
};

// A curve-parameter file: one row per control point, evenly spaced along the crease.
struct PrototypeCurve {
    int fileType = 10;  // 10 (or 2: the same rows with the fold angle in degrees)
    PrototypeMode mode = PrototypeMode::PatternFoldTorsion;
    std::vector<double> curvature3d;  // κ [1/mm] (column 1, "kv")
    std::vector<double> torsion;      // τ [1/mm] (column 2, "tr")
    std::vector<double> alpha;        // α = ρ/2 [rad] (column 3, radians; degrees in type 2)
    std::vector<double> curvature2d;  // κ2D [1/mm] (column 4, "k2d")
};

// The pose file: the 2D placement of the crease in the pattern (m2, 3×3) and the 3D frame of the
// crease's first point (m3, 4×4, OpenGL column order: the file's rows are T, N, B and the
// position).
struct PrototypePose {
    Eigen::Matrix3d pattern = Eigen::Matrix3d::Identity();  // columns t, n2, (x, y, 1)
    Eigen::Matrix4d frame = Eigen::Matrix4d::Identity();    // columns T, N, B, (X, 1)
};

// The prototype's crease: 40 samples 5 mm apart (its default resolution), so 195 mm long.
inline constexpr double kPrototypeCreaseLength = 195.0;
// The most control points the prototype's files hold (its MAX_CPCNT).
inline constexpr int kPrototypeMaxControlPoints = 10;

// Parsers: throw FileFormatError naming the source and the line for anything that is not what
// the prototype writes (wrong header, too few or too many rows, non-numbers, NaN, Inf). A file
// type or mode Rotafold does not import is refused with a message saying which it is and what to
// do.
PrototypeCurve parsePrototypeCurve(std::string_view text, const std::string& source);
PrototypePose parsePrototypePose(std::string_view text, const std::string& source);
// A ruling file: the left ruling angles on the first line, the right ones on the second, in
// radians, as many as the design has control points.
RulingParameters parsePrototypeRulings(std::string_view text, const std::string& source);

PrototypeCurve readPrototypeCurve(const std::filesystem::path& path);
PrototypePose readPrototypePose(const std::filesystem::path& path);
RulingParameters readPrototypeRulings(const std::filesystem::path& path);

struct PrototypeImport {
    Project project;
    // What the mapping changed or could not keep, for the user to read.
    std::vector<std::string> notes;
};

// A project of `segments` segments from a curve-parameter file (and its pose): the crease with
// the file's 2D curvature control values, a flat key frame and the file's state as the final key
// frame (fold ρ = 2α and torsion at the control points; its pose from m3 when given). Throws
// InvalidInputError / GeometryError with the reason when the design cannot be laid out.
PrototypeImport importPrototype(const PrototypeCurve& curve,
                                const std::optional<PrototypePose>& pose, int segments);

}  // namespace rotafold
