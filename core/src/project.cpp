#include "rotafold/project.h"

#include <cmath>
#include <string>

#include "rotafold/error.h"

namespace rotafold {

void Project::validate() const {
    pattern.validate();
    editSampling.validate();
    exportSampling.validate();
    if (keyFrames.empty()) {
        throw InvalidInputError("a project needs at least one key frame");
    }
    for (std::size_t k = 0; k < keyFrames.size(); ++k) {
        const KeyFrame& key = keyFrames[k];
        const std::string which = "key frame " + std::to_string(k) + " ('" + key.name + "'): ";
        try {
            key.fold.validate();
        } catch (const InvalidInputError& error) {
            throw InvalidInputError(which + error.what());
        }
        if (!std::isfinite(key.time)) {
            throw InvalidInputError(which + "its time must be a finite number");
        }
        if (k > 0 && !(key.time > keyFrames[k - 1].time)) {
            throw InvalidInputError(which + "key frame times must increase strictly");
        }
        if (!key.pose.rotation.coeffs().allFinite() || !key.pose.translation.allFinite()) {
            throw InvalidInputError(which + "its pose contains NaN or Inf");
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

}  // namespace rotafold
