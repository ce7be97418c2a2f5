#include "rotafold/fold_parameters.h"

#include <cmath>
#include <numbers>
#include <string>

#include "rotafold/error.h"
#include "rotafold/pchip.h"

namespace rotafold {

namespace {
void requireList(const char* what, const std::vector<double>& values) {
    if (values.empty() || values.size() > 1000) {
        throw InvalidInputError(std::string(what) +
                                " needs between 1 and 1000 control values (got " +
                                std::to_string(values.size()) + ")");
    }
    for (std::size_t j = 0; j < values.size(); ++j) {
        if (!std::isfinite(values[j])) {
            throw InvalidInputError(std::string(what) + " control value " + std::to_string(j) +
                                    " is not a finite number");
        }
    }
}
}  // namespace

bool FoldParameters::isFlat() const {
    for (double rho : foldAngle) {
        if (rho != 0.0) {
            return false;
        }
    }
    return true;
}

void FoldParameters::validate() const {
    requireList("the fold angle", foldAngle);
    requireList("the torsion", torsion);
    for (std::size_t j = 0; j < foldAngle.size(); ++j) {
        if (std::abs(foldAngle[j]) >= std::numbers::pi) {
            throw InvalidInputError("fold angle control value " + std::to_string(j) +
                                    " must be strictly between -180 and 180 degrees (got " +
                                    std::to_string(foldAngle[j] * 180.0 / std::numbers::pi) + ")");
        }
    }
    for (std::size_t j = 0; j < torsion.size(); ++j) {
        if (std::abs(torsion[j]) > 1.0) {
            throw InvalidInputError("torsion control value " + std::to_string(j) +
                                    " must be within +-1 /mm (got " + std::to_string(torsion[j]) +
                                    ")");
        }
    }
}

void RulingParameters::validate() const {
    requireList("the left ruling angle", leftAngle);
    requireList("the right ruling angle", rightAngle);
    for (const auto* list : {&leftAngle, &rightAngle}) {
        for (double beta : *list) {
            if (beta <= 0.0 || beta >= std::numbers::pi) {
                throw InvalidInputError(
                    "ruling angles must be strictly between 0 and 180 degrees (got " +
                    std::to_string(beta * 180.0 / std::numbers::pi) + ")");
            }
        }
    }
    if (!std::isfinite(foldAngleAtStart) || foldAngleAtStart == 0.0 ||
        std::abs(foldAngleAtStart) >= std::numbers::pi) {
        throw InvalidInputError(
            "the inverse mode needs the fold angle at the crease start, non-zero and strictly "
            "between -180 and 180 degrees: rulings do not determine the flat state");
    }
}

FoldParameters resampleFold(const FoldParameters& fold, std::size_t controlValues) {
    if (controlValues < 1 || controlValues > 1000) {
        throw InvalidInputError("a fold needs between 1 and 1000 control values (got " +
                                std::to_string(controlValues) + ")");
    }
    auto resample = [&](const std::vector<double>& values) {
        const Pchip profile(values, 1.0);
        std::vector<double> out(controlValues);
        for (std::size_t j = 0; j < controlValues; ++j) {
            out[j] =
                controlValues > 1
                    ? profile.value(static_cast<double>(j) / static_cast<double>(controlValues - 1))
                    : profile.value(0.5);
        }
        return out;
    };
    return {resample(fold.foldAngle), resample(fold.torsion)};
}

}  // namespace rotafold
