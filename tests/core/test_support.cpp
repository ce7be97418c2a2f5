#include "core/test_support.h"

#include <fstream>
#include <stdexcept>

namespace rotafold::test {

CreasePatternSpec creaseA() {
    CreasePatternSpec spec;
    spec.segmentCount = 6;
    spec.boundaryLength = 200.0;
    spec.creaseStartAngle = -0.22992184100141289;
    spec.creaseCurvature = {1.0 / 380.0};
    return spec;
}

CreasePatternSpec creaseB() {
    CreasePatternSpec spec = creaseA();
    spec.creaseStartAngle = -12.0 * kDeg;
    spec.creaseCurvature = {0.0045, 0.0030, 0.0020, 0.0028, 0.0040};
    return spec;
}

FoldParameters foldC() {
    FoldParameters fold;
    fold.foldAngle = {84 * kDeg, 87 * kDeg, 90 * kDeg, 92 * kDeg, 94 * kDeg};
    fold.torsion = {2e-4, -1e-4, 2e-4, 1e-4, -1e-4};
    return fold;
}

FoldParameters constantFold(double rhoDegrees, double torsion) {
    FoldParameters fold;
    fold.foldAngle = {rhoDegrees * kDeg};
    fold.torsion = {torsion};
    return fold;
}

Sampling samplingWith(int creaseSamples) {
    Sampling sampling;
    sampling.creaseSamples = creaseSamples;
    return sampling;
}

SegmentBuilder builderFor(const CreasePatternSpec& spec, int creaseSamples) {
    return SegmentBuilder(CreasePattern(spec), samplingWith(creaseSamples));
}

std::string dataPath(const std::string& relative) {
    return std::string(ROTAFOLD_TEST_DATA_DIR) + "/" + relative;
}

std::string examplePath(const std::string& name) {
    return std::string(ROTAFOLD_EXAMPLES_DIR) + "/" + name;
}

std::string handMadeSpherePath() {
    return ROTAFOLD_HANDMADE_SPHERE_FILE;
}

namespace {
nlohmann::json load(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error("cannot open test data " + path);
    }
    return nlohmann::json::parse(in);
}
}  // namespace

nlohmann::json readJson(const std::string& relative) {
    return load(dataPath(relative));
}

const nlohmann::json& referenceValues() {
    static const nlohmann::json values = load(dataPath("reference/reference_values.json"));
    return values;
}

const nlohmann::json& referenceExample() {
    static const nlohmann::json values = load(dataPath("reference/reference_example.json"));
    return values;
}

FoldParameters referenceFold(const std::string& state) {
    const auto& key = referenceExample()[state]["key"];
    FoldParameters fold;
    fold.foldAngle.clear();
    for (double rho : key["rho_deg"]) {
        fold.foldAngle.push_back(rho * kDeg);
    }
    fold.torsion = key["tau"].get<std::vector<double>>();
    return fold;
}

SegmentPose referencePose(const std::string& state, int creaseSamples) {
    const auto& result = referenceExample()[state]["results"]["n" + std::to_string(creaseSamples)];
    Eigen::Matrix3d rotation;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            rotation(r, c) = result["R"][r][c];
        }
    }
    SegmentPose pose;
    pose.rotation = Eigen::Quaterniond(rotation).normalized();
    pose.translation = Eigen::Vector3d(result["t"][0].get<double>(), result["t"][1].get<double>(),
                                       result["t"][2].get<double>());
    return pose;
}

}  // namespace rotafold::test
