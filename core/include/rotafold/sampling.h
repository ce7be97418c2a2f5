#pragma once
// How densely a segment is discretised (math.md §3.1, §5.2). Defaults are the editing density.

namespace rotafold {

struct Sampling {
    // Crease vertices n: rulings and mesh columns. 41 while editing, 161 for export/evaluation.
    int creaseSamples = 41;
    // Magnus-4 sub-steps per crease interval; decouples crease accuracy from mesh density.
    int integratorSubsteps = 4;
    // Samples K on a boundary crease for the gap metric.
    int gapSamples = 100;
    // Straight pieces per curved boundary crease or arc rim in the discretised segment outline.
    int curveSegments = 64;

    bool operator==(const Sampling&) const = default;

    // Throws InvalidInputError naming the field when a value is outside its sane range.
    void validate() const;
};

// The default for evaluation and export: meets 1e-4 mm flatness/isometry and 1e-4° angle sums
// on every bundled state (math.md §4.3: the closed state needs n > 81).
inline Sampling exportSampling() {
    Sampling sampling;
    sampling.creaseSamples = 161;
    return sampling;
}

}  // namespace rotafold
