#pragma once
// Builds the folded segment from fold angle and torsion (forward mode) or from ruling angles
// given on the flat pattern (inverse mode), MATH.md §1.4–§1.8, §2, §3.

#include <optional>

#include "rotafold/crease_pattern.h"
#include "rotafold/fold_parameters.h"
#include "rotafold/pchip.h"
#include "rotafold/sampling.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

// The sign variants of the ruling formula. Only `Derived` is developable; the others exist so
// that tests can show the metrics detect a wrong sign (MATH.md §4.4).
enum class RulingFormula { Derived, TorsionSignFlipped, FoldRateSignFlipped };

struct BuildOptions {
    // Direction of approach for the flat state (MATH.md §2.3): the fold whose ε-multiple the
    // flat state is the limit of, usually the next key frame. Without it flat rulings are 90°.
    std::optional<FoldParameters> flatLimitDirection;
    RulingFormula rulingFormula = RulingFormula::Derived;
    // Only what measureRulings() reads: the crease samples, the rulings and their flat ends,
    // without the faces, the outline's corners and the boundary creases (half a build's time).
    // The ruling measures of such a shape are those of the full one.
    bool rulingsOnly = false;
};

// The inverse mode's fold angle and torsion as functions of arc length (MATH.md §1.8).
class InverseFold {
public:
    InverseFold(const CreasePattern& pattern, const RulingParameters& rulings, int gridIntervals);
    // α, α' and τ at arc length s.
    void evaluate(double s, double& alpha, double& alphaRate, double& torsion) const;
    double rulingAngle(double s, Side side) const;
    // Fold angle ρ and torsion at `controlPoints` evenly spaced points, for a key frame.
    FoldParameters toFoldParameters(int controlPoints) const;
    bool infeasible() const { return m_infeasible; }
    double maxSinAlpha() const { return m_maxSinAlpha; }
    // Where |sin α| is largest [mm]: where infeasible rulings first fold the paper through.
    double maxSinAlphaArcLength() const { return m_maxSinAlphaArcLength; }

private:
    double logSinAlphaRate(double s) const;  // (κ2D/2)(cot βL − cot βR)

    const CreasePattern* m_pattern;
    Pchip m_left, m_right;
    double m_sign = 1.0;
    double m_step = 0.0;
    std::vector<double> m_logSin;  // ln|sin α| on the grid
    std::vector<double> m_rate;    // its derivative on the grid
    bool m_infeasible = false;
    double m_maxSinAlpha = 0.0;
    double m_maxSinAlphaArcLength = 0.0;
};

// Reuses the flat crease between rebuilds: it depends only on the pattern and the sampling.
class SegmentBuilder {
public:
    // Throws InvalidInputError for a bad sampling.
    SegmentBuilder(CreasePattern pattern, Sampling sampling);

    const CreasePattern& pattern() const { return m_pattern; }
    const Sampling& sampling() const { return m_sampling; }
    const FlatCrease& flatCrease() const { return m_flat; }
    // Whether this is the builder of `spec` at `sampling` (what makeBuilder() would make), so
    // that a copy of it can stand in for building one.
    bool builtFor(const CreasePatternSpec& spec, const Sampling& sampling) const {
        return m_pattern.spec() == spec && m_sampling == sampling;
    }

    // Forward mode. Throws InvalidInputError for invalid fold parameters.
    SegmentShape build(const FoldParameters& fold, const BuildOptions& options = {}) const;
    // The same into an existing shape, reusing its memory: for repeated rebuilds (dragging,
    // motion evaluation) this avoids reallocating and faulting in fresh pages every time.
    void build(const FoldParameters& fold, const BuildOptions& options, SegmentShape& shape) const;
    // Inverse mode: rulings given on the flat pattern. The shape's foldInfeasible flag is set
    // (and the fold clamped just below 180°) when the rulings demand |ρ| >= 180°.
    SegmentShape buildFromRulings(const RulingParameters& rulings) const;

private:
    struct SampleAngles;
    // The mode-independent construction: Frenet integration, rulings, clipping, faces.
    // `foldAtNodes(arcLength, curvature2d, kappa, torsion)` fills κ (3D) and τ at the Gauss
    // nodes, `anglesAtSamples(arcLength, curvature2d, angles)` the SampleAngles of every crease
    // sample.
    template <class FoldAtNodes, class AnglesAtSamples>
    void assemble(FoldAtNodes&& foldAtNodes, AnglesAtSamples&& anglesAtSamples, SegmentShape& shape,
                  bool rulingsOnly = false) const;

    CreasePattern m_pattern;
    Sampling m_sampling;
    int m_substeps = 1;  // integrationSubsteps(m_sampling)
    FlatCrease m_flat;
    // The Gauss nodes of every integration sub-step in order (two per sub-step) and κ2D there:
    // they depend only on the pattern and the sampling, so a rebuild does not re-evaluate them.
    std::vector<double> m_nodeArcLength;
    std::vector<double> m_nodeCurvature;
    std::vector<double> m_stepLength;         // of each sub-step, as integrateFrenet() computes it
    std::vector<double> m_midpointArcLength;  // of each crease interval
};

}  // namespace rotafold
