#pragma once
// How densely a segment is discretised (MATH.md §3.1, §5.2). Defaults are the editing density.

namespace rotafold {

struct Sampling {
    // Crease vertices n: rulings and mesh columns. The editing and export defaults are 161
    // (editingSampling(), exportSampling()); 41 is the coarse sampling of tests and quick checks.
    int creaseSamples = 41;
    // Magnus-4 sub-steps per crease interval; decouples crease accuracy from mesh density.
    // Dense samplings use fewer (integrationSubsteps below), never shorter steps than L/640.
    int integratorSubsteps = 4;
    // Samples K on a boundary crease for the gap metric.
    int gapSamples = 100;
    // Straight pieces per curved boundary crease or arc rim in the discretised segment outline.
    int curveSegments = 64;

    bool operator==(const Sampling&) const = default;

    // Throws InvalidInputError naming the field when a value is outside its sane range.
    void validate() const;
};

// Magnus-4 steps over the whole crease beyond which more sub-steps no longer improve it: 640 is
// the export sampling's n = 161 with 4 sub-steps, whose crease is within 2e-11 mm of the exact
// curve (MATH.md §3.2). At n = 1000 one sub-step is finer than that (1e-12 mm). (320 steps, 2 at
// n = 161, would rebuild in two thirds of the time with the crease end within 2.8e-10 mm, but
// move the optimised poses enough to change Generate Motion's choices on the bundled sphere.)
inline constexpr int kFinestCreaseSteps = 640;

// The sub-steps per crease interval the integrator takes: the requested ones, but no more than
// keep the whole crease at kFinestCreaseSteps steps or fewer, and at least one. Identical to the
// requested count up to n = 161 at 4 sub-steps; it keeps dense samplings from paying for
// accuracy far below round-off of the mesh (a 1000-sample rebuild took 4 times as long).
inline int integrationSubsteps(const Sampling& sampling) {
    const int intervals = sampling.creaseSamples - 1;
    const int enough = (kFinestCreaseSteps + intervals - 1) / intervals;  // ⌈640 / (n − 1)⌉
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

// The default while editing, for new projects and files that do not say: the export sampling, so
// that what a drag shows is what the exports get (a project keeps its own setting, and the user
// can choose a coarser one).
inline Sampling editingSampling() {
    return exportSampling();
}

// The shape searches (Generate Motion, the seam closure, Optimise Shape) build their candidates
// at the editing sampling but with at most this many crease samples: a search builds tens of
// thousands of shapes, and what it finds is verified at the export sampling.
inline constexpr int kSearchCreaseSamples = 41;
inline Sampling searchSampling(const Sampling& editing) {
    Sampling sampling = editing;
    if (sampling.creaseSamples > kSearchCreaseSamples) {
        sampling.creaseSamples = kSearchCreaseSamples;
    }
    return sampling;
}

}  // namespace rotafold
