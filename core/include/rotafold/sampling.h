#pragma once
// How densely a segment is discretised (MATH.md §3.1, §5.2). Defaults are the editing density.

namespace rotafold {

struct Sampling {
    // Crease vertices n: rulings and mesh columns. 41 while editing, 161 for export/evaluation.
    int creaseSamples = 41;
    // Magnus-4 sub-steps per crease interval; decouples crease accuracy from mesh density.
    // Dense samplings use fewer (integrationSubsteps below), never shorter steps than L/320.
    int integratorSubsteps = 4;
    // Samples K on a boundary crease for the gap metric.
    int gapSamples = 100;
    // Straight pieces per curved boundary crease or arc rim in the discretised segment outline.
    int curveSegments = 64;

    bool operator==(const Sampling&) const = default;

    // Throws InvalidInputError naming the field when a value is outside its sane range.
    void validate() const;
};

// Magnus-4 steps over the whole crease beyond which more sub-steps no longer pay: 320, the
// export sampling's n = 161 with 2 sub-steps, whose crease end is within 2.8e-10 mm of an
// integration in 200 000 steps (MATH.md §3.2; more accurate than one step per interval at
// n = 1000, 1.3e-9 mm, and far below the mesh's own errors, 1e-5 mm). 640 steps (4 sub-steps at
// n = 161) were 2e-11 mm and half of a rebuild at the editing sampling n = 161 took twice as
// long.
inline constexpr int kFinestCreaseSteps = 320;

// The sub-steps per crease interval the integrator takes: the requested ones, but no more than
// keep the whole crease at kFinestCreaseSteps steps or fewer, and at least one. Identical to the
// requested count up to n = 81 at 4 sub-steps; it keeps dense samplings from paying for
// accuracy far below round-off of the mesh.
inline int integrationSubsteps(const Sampling& sampling) {
    const int intervals = sampling.creaseSamples - 1;
    const int enough = (kFinestCreaseSteps + intervals - 1) / intervals;  // ⌈320 / (n − 1)⌉
    const int substeps =
        sampling.integratorSubsteps < enough ? sampling.integratorSubsteps : enough;
    return substeps > 1 ? substeps : 1;
}

// The default for evaluation and export: meets 1e-4 mm flatness/isometry and 1e-4° angle sums
// on every bundled state (MATH.md §4.3: the closed state needs n > 81).
inline Sampling exportSampling() {
    Sampling sampling;
    sampling.creaseSamples = 161;
    return sampling;
}

}  // namespace rotafold
