#include "fuzz_checks.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <typeinfo>

#include "rotafold/crease_pattern.h"
#include "rotafold/error.h"
#include "rotafold/fold_format.h"
#include "rotafold/metrics.h"
#include "rotafold/project.h"
#include "rotafold/project_file.h"
#include "rotafold/prototype_files.h"
#include "rotafold/segment_builder.h"

namespace rotafold::fuzz {

namespace {

// Building is the slow part; beyond this sampling a fuzz input checks the parsing only, so that
// the fuzzer keeps thousands of executions per second.
constexpr int kMaxBuiltCreaseSamples = 400;
constexpr std::size_t kMaxBuiltKeyFrames = 3;
// The largest isometry error of a valid segment, relative to its boundary length. The error is
// the discretisation's crease-chord defect h³(κ² − κ2D²)/24 (MATH.md §4.3), 1e-4 mm on the
// examples at n = 41; a torn mesh is off by a good part of the segment.
constexpr double kRelativeIsometryTolerance = 1e-2;
// Below this sampling the mesh does not resolve the fold's variation along the crease (found
// by fuzzing: n = 3 with the fold going 0 → 57° → 0 is 4 mm off, reported as such by the
// isometry metric); the bound is a property of the converged discretisation (MATH.md §4.3).
constexpr int kMinIsometricSamples = 21;

void require(bool condition, const std::string& what) {
    if (!condition) {
        throw InvariantBroken(what);
    }
}

// A user-facing rejection, or rethrown: an internal assertion throws the base class itself.
template <typename Work>
Outcome acceptOrReject(Work&& work) {
    try {
        work();
        return Outcome::Accepted;
    } catch (const InvalidInputError&) {
    } catch (const GeometryError&) {
    } catch (const FileFormatError&) {
    } catch (const CancelledError&) {
        throw InvariantBroken("nothing cancels, yet CancelledError was thrown");
    }
    return Outcome::Rejected;
}

void checkRoundTrip(const Project& project) {
    const std::string text = serializeProject(project);
    Project again;
    try {
        again = parseProject(text, "round trip");
    } catch (const Error& error) {
        throw InvariantBroken(std::string("a saved project does not read back: ") + error.what());
    }
    require(again == project, "a project changed through save and read");
}

void checkBuilds(const Project& project) {
    if (project.editSampling.creaseSamples > kMaxBuiltCreaseSamples) {
        return;
    }
    const SegmentBuilder builder(CreasePattern(project.pattern), project.editSampling);
    const std::size_t keys = std::min(project.keyFrames.size(), kMaxBuiltKeyFrames);
    for (std::size_t k = 0; k < keys; ++k) {
        BuildOptions options;
        options.flatLimitDirection = project.flatLimitDirection(static_cast<int>(k));
        const SegmentShape shape = builder.build(project.keyFrames[k].fold, options);
        require(!shape.vertices3d.empty(), "a built segment has no vertices");
        const SegmentMetrics metrics = measureSegment(shape);
        // Developable by construction while the rulings do not cross (MATH.md §3.5); crossing
        // rulings make faces that cannot unfold, and the frame is reported invalid instead.
        require(std::isfinite(metrics.isometryMax), "a segment's isometry error is not a number");
        const double tolerance = kRelativeIsometryTolerance * project.pattern.boundaryLength;
        require(!metrics.valid() || builder.sampling().creaseSamples < kMinIsometricSamples ||
                    metrics.isometryMax < tolerance,
                "a valid segment is not isometric to the paper (" +
                    std::to_string(metrics.isometryMax) + " mm)");
    }
}

}  // namespace

Outcome checkProjectReader(std::string_view bytes) {
    Project project;
    if (acceptOrReject([&] { project = parseProject(bytes, "fuzz input"); }) == Outcome::Rejected) {
        return Outcome::Rejected;
    }
    checkRoundTrip(project);
    return acceptOrReject([&] { checkBuilds(project); });
}

Outcome checkFoldImporter(std::string_view bytes) {
    Project project;
    if (acceptOrReject([&] { project = importFold(bytes, "fuzz input"); }) == Outcome::Rejected) {
        return Outcome::Rejected;
    }
    try {
        project.validate();
    } catch (const Error& error) {
        throw InvariantBroken(std::string("an imported project is invalid: ") + error.what());
    }
    checkRoundTrip(project);
    return Outcome::Accepted;
}

Outcome checkPrototypeReaders(std::string_view bytes) {
    bool accepted = false;
    auto finite = [](const std::vector<double>& values) {
        return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
    };
    if (acceptOrReject([&] {
            const PrototypeCurve curve = parsePrototypeCurve(bytes, "fuzz");
            const std::size_t n = curve.alpha.size();
            require(n >= 2 && n <= static_cast<std::size_t>(kPrototypeMaxControlPoints),
                    "a curve file was read with a row count outside 2 … 10");
            require(curve.torsion.size() == n && curve.curvature2d.size() == n &&
                        curve.curvature3d.size() == n,
                    "a curve file's columns differ in length");
            require(finite(curve.alpha) && finite(curve.torsion) && finite(curve.curvature2d) &&
                        finite(curve.curvature3d),
                    "a curve file was read with a value that is not finite");
            for (double alpha : curve.alpha) {
                require(std::abs(alpha) <= 0.5 * 3.14159265358979323846 + 1e-6,
                        "a curve file was read with |α| beyond 90°");
            }
        }) == Outcome::Accepted) {
        accepted = true;
    }
    if (acceptOrReject([&] {
            const PrototypePose pose = parsePrototypePose(bytes, "fuzz");
            require(pose.frame.allFinite() && pose.pattern.allFinite(),
                    "a pose file was read with a value that is not finite");
        }) == Outcome::Accepted) {
        accepted = true;
    }
    if (acceptOrReject([&] {
            const RulingParameters rulings = parsePrototypeRulings(bytes, "fuzz");
            require(
                !rulings.leftAngle.empty() && rulings.leftAngle.size() == rulings.rightAngle.size(),
                "a ruling file was read with unequal sides");
            for (const auto* side : {&rulings.leftAngle, &rulings.rightAngle}) {
                for (double beta : *side) {
                    require(beta > 0.0 && beta < 3.14159265358979323846,
                            "a ruling file was read with an angle outside (0, π)");
                }
            }
        }) == Outcome::Accepted) {
        accepted = true;
    }
    return accepted ? Outcome::Accepted : Outcome::Rejected;
}

}  // namespace rotafold::fuzz
