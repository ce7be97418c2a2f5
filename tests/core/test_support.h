#pragma once
// Shared fixtures for the core tests: the verification patterns of MATH.md §4.2 and the
// reference data files.

#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "rotafold/crease_pattern.h"
#include "rotafold/fold_parameters.h"
#include "rotafold/sampling.h"
#include "rotafold/segment_builder.h"
#include "rotafold/segment_pose.h"

namespace rotafold::test {

constexpr double kDeg = std::numbers::pi / 180.0;

// Whether this build runs under AddressSanitizer (GCC defines __SANITIZE_ADDRESS__, Clang
// answers __has_feature). Brute-force references (every pair of triangles) run 100–200× slower
// there at -O1; a test may then judge fewer inputs — the sanitizers look at the code paths, the
// optimised builds at the whole corpus.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitizedBuild = true;
#else
constexpr bool kSanitizedBuild = false;
#endif
#else
constexpr bool kSanitizedBuild = false;
#endif

// Crease A: a circular arc κ2D = 1/380 to the rim midpoint (also the reference project's crease).
CreasePatternSpec creaseA();
// Crease B: κ2D = [0.0045, 0.0030, 0.0020, 0.0028, 0.0040], θ0 = −12°.
CreasePatternSpec creaseB();
// Case C's fold: ρ = [84, 87, 90, 92, 94]°, τ = [2, −1, 2, 1, −1]·1e-4 /mm.
FoldParameters foldC();
FoldParameters constantFold(double rhoDegrees, double torsion);

Sampling samplingWith(int creaseSamples);
SegmentBuilder builderFor(const CreasePatternSpec& spec, int creaseSamples);

// The fold (ρ in degrees → radians, τ) and the stored world pose of a reference state
// ("flat", "dome", "closed") of reference_example.json.
FoldParameters referenceFold(const std::string& state);
SegmentPose referencePose(const std::string& state, int creaseSamples);

const nlohmann::json& referenceValues();  // tests/data/reference/reference_values.json (MATH.md §7)
const nlohmann::json&
referenceExample();  // tests/data/reference/reference_example.json (MATH.md §5.7)
std::string dataPath(const std::string& relative);
// Parses a JSON file under tests/data.
nlohmann::json readJson(const std::string& relative);
std::string examplePath(const std::string& name);
// The origami sphere with its hand-made 8-key motion (tests/data), a fixture that stays put
// while the bundled example's motion is regenerated.
std::string handMadeSpherePath();

}  // namespace rotafold::test
