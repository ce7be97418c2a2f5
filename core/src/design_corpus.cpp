#include "rotafold/design_corpus.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "rotafold/error.h"

namespace rotafold {

namespace {

constexpr double kPi = std::numbers::pi;

// SplitMix64 (Steele, Lea & Flood 2014): a tiny generator whose output is fixed by its seed.
class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed) : m_state(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (m_state += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    // Uniform in [0, 1): the top 53 bits, exactly representable.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

private:
    std::uint64_t m_state;
};

// Roberts' R_d sequence: u_k = frac(offset + k·α_i) with α_i = g^−(i+1), g the root of
// x^(d+1) = x + 1. Its prefixes are evenly spread in every dimension and jointly, so the
// first 20 designs already cover each range; the seed shifts the whole sequence.
constexpr int kDimensions = 6;
double robertsAlpha(int dimension) {
    double g = 1.5;
    for (int i = 0; i < 60; ++i) {
        g = std::pow(1.0 + g, 1.0 / (kDimensions + 1));
    }
    return std::pow(g, -(dimension + 1));
}

double fractional(double x) {
    return x - std::floor(x);
}

}  // namespace

void DesignCorpusOptions::validate() const {
    if (count < 1 || count > 10000) {
        throw InvalidInputError("a design corpus has between 1 and 10000 designs");
    }
    if (minSegments < 3 || maxSegments > 64 || minSegments > maxSegments) {
        throw InvalidInputError("the corpus' segment counts must lie in 3 … 64, lowest first");
    }
    if (!(maxBoundaryCurvature >= 0.0 && maxBoundaryCurvature <= 0.005)) {
        throw InvalidInputError("the corpus' boundary curvature bound must be in [0, 0.005] /mm");
    }
    if (maxCreaseControlValues < 1 || maxCreaseControlValues > 9) {
        throw InvalidInputError("the corpus' crease curvature values must number 1 … 9");
    }
    if (!(minFinalFold > 0.0 && minFinalFold <= maxFinalFold && maxFinalFold < kPi)) {
        throw InvalidInputError(
            "the corpus' final fold angles must lie in (0°, 180°), lowest first");
    }
    if (frameCount < 3 || frameCount > kMaxFrameCount) {
        throw InvalidInputError("the corpus' motions need at least 3 frames");
    }
    if (foldControlValues < 1 || foldControlValues > 50) {
        throw InvalidInputError("the corpus' key frames need 1 … 50 fold control values");
    }
}

double creaseStartAngleToRimMiddle(CreasePatternSpec spec) {
    // The crease's end drifts monotonically across the rim as θ0 sweeps between the boundary
    // creases; start angles whose crease leaves through a boundary crease bound the search.
    const double half = kPi / spec.segmentCount;
    auto endOffset = [&](double theta, double& offset) {
        spec.creaseStartAngle = theta;
        try {
            offset = CreasePattern(spec).creaseEnd().y();
            return true;
        } catch (const GeometryError&) {
            return false;
        }
    };
    // The valid start angles form one interval; scan for a sign change of the end's offset.
    constexpr int kScan = 24;
    double previousTheta = 0.0, previousOffset = 0.0;
    bool havePrevious = false;
    for (int i = 1; i < kScan; ++i) {
        const double theta = -half + 2.0 * half * i / kScan;
        double offset = 0.0;
        if (!endOffset(theta, offset)) {
            havePrevious = false;
            continue;
        }
        if (offset == 0.0) {
            return theta;
        }
        if (havePrevious && (offset > 0.0) != (previousOffset > 0.0)) {
            double lo = previousTheta, hi = theta, loOffset = previousOffset;
            while (hi - lo > 1e-12) {
                const double mid = 0.5 * (lo + hi);
                double midOffset = 0.0;
                if (!endOffset(mid, midOffset)) {
                    break;  // cannot happen inside the valid interval; keep the bracket
                }
                if ((midOffset > 0.0) == (loOffset > 0.0)) {
                    lo = mid;
                    loOffset = midOffset;
                } else {
                    hi = mid;
                }
            }
            return 0.5 * (lo + hi);
        }
        previousTheta = theta;
        previousOffset = offset;
        havePrevious = true;
    }
    throw GeometryError(
        "no crease start angle makes this crease end on the middle of the rim: it leaves the "
        "segment through a boundary crease; use a smaller crease curvature or fewer segments");
}

std::vector<CorpusDesign> makeDesignCorpus(const DesignCorpusOptions& options) {
    options.validate();
    std::vector<CorpusDesign> corpus;
    SplitMix64 offsets(options.seed);
    double offset[kDimensions];
    for (double& o : offset) {
        o = offsets.uniform();
    }
    for (int k = 0; k < options.count; ++k) {
        auto u = [&](int dimension) {
            return fractional(offset[dimension] + (k + 1) * robertsAlpha(dimension));
        };
        // The details the sequence does not spread (signs, the curvature's variation along the
        // crease) come from a stream of the design's own.
        SplitMix64 own(options.seed * 0x100000001B3ULL + static_cast<std::uint64_t>(k) + 1);
        CreasePatternSpec spec;
        const int segmentRange = options.maxSegments - options.minSegments + 1;
        spec.segmentCount =
            options.minSegments + std::min(segmentRange - 1, static_cast<int>(u(0) * segmentRange));
        spec.boundaryLength = 200.0;
        spec.boundaryCurvature = options.maxBoundaryCurvature * (2.0 * u(1) - 1.0);
        spec.rim = u(2) < 0.5 ? RimShape::Straight : RimShape::Arc;
        const int values = 1 + std::min(options.maxCreaseControlValues - 1,
                                        static_cast<int>(u(3) * options.maxCreaseControlValues));
        // The crease bends by a fraction of the segment's angle, as the bundled designs do (their
        // start angles are 32–51 % of the half angle): κ·L/2 ≈ bend·π/N.
        const double bend = 0.25 + 0.35 * u(4);
        const double sign = own.uniform() < 0.5 ? -1.0 : 1.0;  // mirrored designs
        const double kappa = sign * bend * 2.0 * kPi / (spec.segmentCount * spec.boundaryLength);
        std::vector<double> variation(static_cast<std::size_t>(values), 0.0);
        for (double& v : variation) {
            v = values > 1 ? 0.8 * own.uniform() - 0.4 : 0.0;  // ±40 % along the crease
        }
        const double finalFold =
            options.minFinalFold + (options.maxFinalFold - options.minFinalFold) * u(5);
        // A crease that cannot reach the rim's middle bends less, until it does.
        double scale = 1.0;
        for (int attempt = 0;; ++attempt) {
            spec.creaseCurvature.clear();
            for (double v : variation) {
                spec.creaseCurvature.push_back(kappa * scale * (1.0 + v));
            }
            try {
                spec.creaseStartAngle = creaseStartAngleToRimMiddle(spec);
                break;
            } catch (const GeometryError&) {
                if (attempt == 20) {
                    throw;
                }
                scale *= 0.8;
            }
        }

        CorpusDesign design;
        design.index = k;
        design.finalFold = finalFold;
        char name[96];
        std::snprintf(name, sizeof name, "d%02d-N%d-%s-k%+.4f-c%d-f%.0f", k, spec.segmentCount,
                      spec.rim == RimShape::Arc ? "arc" : "straight", spec.boundaryCurvature,
                      values, finalFold * 180.0 / kPi);
        design.name = name;
        Project& project = design.project;
        project.title =
            "Corpus design " + design.name + " (seed " + std::to_string(options.seed) + ")";
        project.pattern = spec;
        project.motion.frameCount = options.frameCount;
        const auto controls = static_cast<std::size_t>(options.foldControlValues);
        const KeyFrame flat = flatKeyFrame(controls);
        KeyFrame last;
        last.name = "final";
        last.frame = options.frameCount - 1;
        last.fold.foldAngle.assign(controls, finalFold);
        last.fold.torsion.assign(controls, 0.0);
        project.keyFrames = {flat, last};
        project.validate();
        corpus.push_back(std::move(design));
    }
    return corpus;
}

}  // namespace rotafold
