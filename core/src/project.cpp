#include "rotafold/project.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rotafold/error.h"
#include "rotafold/ruling_design.h"

namespace rotafold {

void Project::validate() const {
    pattern.validate();
    editSampling.validate();
    exportSampling.validate();
    validateMotion();
}

void Project::validateMotion() const {
    if (motion.frameCount < 1 || motion.frameCount > kMaxFrameCount) {
        throw InvalidInputError("the motion must have between 1 and " +
                                std::to_string(kMaxFrameCount) + " frames (got " +
                                std::to_string(motion.frameCount) + ")");
    }
    if (!(motion.paperThickness >= 0.0 && motion.paperThickness <= kMaxPaperThickness)) {
        throw InvalidInputError("the paper thickness must be between 0 and " +
                                formatNumber(kMaxPaperThickness) + " mm (got " +
                                formatNumber(motion.paperThickness) + ")");
    }
    if (keyFrames.empty()) {
        throw InvalidInputError("a project needs at least one key frame");
    }
    if (rulingControlPoints < 0 || rulingControlPoints > kMaxRulingControlPoints) {
        throw InvalidInputError("the number of ruling control points must be between 1 and " +
                                std::to_string(kMaxRulingControlPoints) +
                                " (or 0 for the default; got " +
                                std::to_string(rulingControlPoints) + ")");
    }
    for (std::size_t k = 0; k < keyFrames.size(); ++k) {
        const KeyFrame& key = keyFrames[k];
        const std::string which = "key frame " + std::to_string(k) + " ('" + key.name + "'): ";
        try {
            key.fold.validate();
        } catch (const InvalidInputError& error) {
            throw InvalidInputError(which + error.what());
        }
        if (key.frame < 0 || key.frame >= motion.frameCount) {
            throw InvalidInputError(which + "its frame " + std::to_string(key.frame) +
                                    " is outside the motion (frames 0 to " +
                                    std::to_string(motion.frameCount - 1) + ")");
        }
        if (k > 0 && !(key.frame > keyFrames[k - 1].frame)) {
            throw InvalidInputError(which + "key frames must be at strictly increasing frames");
        }
        // Interpolation is per control point, so all key frames share the control points.
        if (key.fold.foldAngle.size() != keyFrames[0].fold.foldAngle.size() ||
            key.fold.torsion.size() != keyFrames[0].fold.torsion.size()) {
            throw InvalidInputError(which + "it has " + std::to_string(key.fold.foldAngle.size()) +
                                    " fold-angle and " + std::to_string(key.fold.torsion.size()) +
                                    " torsion control values, the first key frame " +
                                    std::to_string(keyFrames[0].fold.foldAngle.size()) + " and " +
                                    std::to_string(keyFrames[0].fold.torsion.size()) +
                                    "; all key frames need the same control points");
        }
        if (key.rulings) {
            try {
                validateRulingDesign(*key.rulings);
            } catch (const InvalidInputError& error) {
                throw InvalidInputError(which + "its rulings: " + error.what());
            }
        }
        if (!key.pose.rotation.coeffs().allFinite() || !key.pose.translation.allFinite()) {
            throw InvalidInputError(which + "its pose contains NaN or Inf");
        }
        if (std::abs(key.pose.rotation.squaredNorm() - 1.0) > 1e-6) {
            throw InvalidInputError(which + "its rotation is not a unit quaternion");
        }
    }
}

std::optional<FoldParameters> Project::flatLimitDirection(int index) const {
    const auto count = static_cast<int>(keyFrames.size());
    if (index < 0 || index >= count || !keyFrames[index].fold.isFlat()) {
        return std::nullopt;
    }
    // The direction of approach is the straight path to a folded neighbour; its sign does not
    // matter (cot β is invariant under (a, t) → −(a, t)).
    for (int neighbour : {index + 1, index - 1}) {
        if (neighbour >= 0 && neighbour < count && !keyFrames[neighbour].fold.isFlat()) {
            return keyFrames[neighbour].fold;
        }
    }
    return std::nullopt;
}

int Project::rulingControlCount() const {
    if (rulingControlPoints > 0) {
        return rulingControlPoints;
    }
    const int controlValues =
        keyFrames.empty() ? 1 : static_cast<int>(keyFrames[0].fold.foldAngle.size());
    return std::min(2 * controlValues - 1, kMaxRulingControlPoints);
}

double Project::frameTime(int frame) const {
    return motion.frameCount > 1 ? static_cast<double>(frame) / (motion.frameCount - 1) : 0.0;
}

int Project::keyFrameAt(int frame) const {
    const int index = keyFrameInsertionIndex(frame);
    return index < static_cast<int>(keyFrames.size()) && keyFrames[index].frame == frame ? index
                                                                                         : -1;
}

int Project::keyFrameInsertionIndex(int frame) const {
    const auto it = std::lower_bound(keyFrames.begin(), keyFrames.end(), frame,
                                     [](const KeyFrame& key, int f) { return key.frame < f; });
    return static_cast<int>(it - keyFrames.begin());
}

KeyFrame flatKeyFrame(std::size_t controlValues) {
    KeyFrame flat;
    flat.name = "flat";
    flat.frame = 0;
    flat.fold.foldAngle.assign(controlValues, 0.0);
    flat.fold.torsion.assign(controlValues, 0.0);
    return flat;
}

const char* interpolationName(Interpolation interpolation) {
    return interpolation == Interpolation::MonotoneCubic ? "monotone-cubic" : "linear";
}

Interpolation interpolationFromName(const std::string& name) {
    if (name == "linear") {
        return Interpolation::Linear;
    }
    if (name == "monotone-cubic") {
        return Interpolation::MonotoneCubic;
    }
    throw InvalidInputError("unknown interpolation \"" + name +
                            "\" (use \"linear\" or \"monotone-cubic\")");
}

}  // namespace rotafold
