#include "rotafold/sampling.h"

#include <string>

#include "rotafold/error.h"

namespace rotafold {

namespace {
void requireRange(const char* field, int value, int low, int high) {
    if (value < low || value > high) {
        throw InvalidInputError("sampling '" + std::string(field) + "' must be between " +
                                std::to_string(low) + " and " + std::to_string(high) + " (got " +
                                std::to_string(value) + ")");
    }
}
}  // namespace

void Sampling::validate() const {
    requireRange("crease_samples", creaseSamples, 3, 100000);
    requireRange("integrator_substeps", integratorSubsteps, 1, 64);
    requireRange("gap_samples", gapSamples, 2, 100000);
    requireRange("curve_segments", curveSegments, 1, 10000);
}

}  // namespace rotafold
