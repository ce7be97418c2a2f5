#include "rotafold/segment_builder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rotafold/error.h"
#include "rotafold/fast_trig.h"
#include "rotafold/frenet.h"
#include "simd_double2.h"

namespace rotafold {

namespace {

constexpr double kPi = std::numbers::pi;
// Below this |sin α| the state is flat and rulings come from the direction of approach (§2.3).
constexpr double kFlatSinAlpha = 1e-9;
// Straight-piece rule (§2.2): both terms this small means the rulings are free; use 90°.
constexpr double kStraightTolerance = 1e-12;
// sin 2°: rulings closer to the crease than this are reported as tangent (§2.4).
const double kTangentSin = std::sin(2.0 * kPi / 180.0);
// Grid refinement of the inverse mode's quadrature relative to the crease sampling (§1.8).
constexpr int kInverseGridPerInterval = 8;

// cos β and sin β from K = κ sin α and the numerator of cot β: β = atan2(|K|, sign(K)·numerator)
// (§1.7 robust evaluation) without forming the angle, which the rebuild never needs.
void rulingAngleFrom(double k, double numerator, double& cosine, double& sine) {
    if (std::abs(k) < kStraightTolerance && std::abs(numerator) < kStraightTolerance) {
        cosine = 0.0;  // β = 90°
        sine = 1.0;
        return;
    }
    const double x = k >= 0.0 ? numerator : -numerator;
    const double y = std::abs(k);
    double radius = std::sqrt(x * x + y * y);
    if (!(radius > 1e-150 && radius < 1e150)) {
        radius = std::hypot(x, y);  // the squares under- or overflowed
    }
    const double inverse = 1.0 / radius;  // one division instead of two
    cosine = x * inverse;
    sine = y * inverse;
}

struct DevelopmentMap {
    // Rigid map of the face's flat plane into 3D: x3 = rotation·(x2, 0) + translation.
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Vector3d apply(const Eigen::Vector2d& p) const {
        return rotation * Eigen::Vector3d(p.x(), p.y(), 0.0) + translation;
    }
};

// κ = κ2D / cos α with α = ρ/2 (MATH.md §1.4) at `count` nodes, cosHalfTurn() in both lanes of a
// vector: the same values as the scalar loop, bit for bit, in half its instructions.
void foldedCurvature(const double* curvature2d, const double* foldAngle, std::size_t count,
                     double* kappa) {
    using simd::Double2;
    std::size_t j = 0;
    for (; j + 2 <= count; j += 2) {
        const Double2 alpha = 0.5 * simd::load2(foldAngle + j);
        const Double2 magnitude = simd::select(alpha < 0.0, -alpha, alpha);
        const simd::Mask2 nearZero = magnitude <= detail::kQuarterPi;
        // Neighbouring nodes are almost always on the same side of π/4: one polynomial for both.
        auto reflected = [&] ROTAFOLD_ALWAYS_INLINE_LAMBDA {
            return detail::sinQuarter((detail::kHalfPiHigh - magnitude) + detail::kHalfPiLow);
        };
        Double2 cosine;
        if (simd::all(nearZero)) {
            cosine = detail::cosQuarter(alpha);
        } else if (simd::none(nearZero)) {
            cosine = reflected();
        } else {
            cosine = simd::select(nearZero, detail::cosQuarter(alpha), reflected());
        }
        simd::store2(kappa + j, simd::load2(curvature2d + j) / cosine);
    }
    for (; j < count; ++j) {
        kappa[j] = curvature2d[j] / cosHalfTurn(0.5 * foldAngle[j]);
    }
}

}  // namespace

// ============================================================ inverse mode (§1.8)

InverseFold::InverseFold(const CreasePattern& pattern, const RulingParameters& rulings,
                         int gridIntervals)
    : m_pattern(&pattern) {
    rulings.validate();
    const double length = pattern.creaseLength();
    m_left = Pchip(rulings.leftAngle, length);
    m_right = Pchip(rulings.rightAngle, length);
    m_sign = rulings.foldAngleAtStart > 0.0 ? 1.0 : -1.0;
    const int intervals = std::max(gridIntervals, 1);
    m_step = length / intervals;
    m_logSin.resize(intervals + 1);
    m_rate.resize(intervals + 1);
    m_logSin[0] = std::log(std::abs(std::sin(0.5 * rulings.foldAngleAtStart)));
    m_rate[0] = logSinAlphaRate(0.0);
    for (int k = 1; k <= intervals; ++k) {
        // Simpson's rule per grid interval (the prototype's trapezoid is one order lower).
        const double s0 = (k - 1) * m_step;
        const double middle = logSinAlphaRate(s0 + 0.5 * m_step);
        m_rate[k] = logSinAlphaRate(k * m_step);
        m_logSin[k] = m_logSin[k - 1] + m_step / 6.0 * (m_rate[k - 1] + 4.0 * middle + m_rate[k]);
    }
    for (std::size_t k = 0; k < m_logSin.size(); ++k) {
        const double sinAlpha = std::exp(m_logSin[k]);
        if (sinAlpha > m_maxSinAlpha) {
            m_maxSinAlpha = sinAlpha;
            m_maxSinAlphaArcLength = static_cast<double>(k) * m_step;
        }
    }
    m_infeasible = m_maxSinAlpha >= 1.0;
}

double InverseFold::logSinAlphaRate(double s) const {
    const double betaL = m_left.value(s);
    const double betaR = m_right.value(s);
    const double k2d = m_pattern->creaseCurvature().value(s);
    return 0.5 * k2d * (std::cos(betaL) / std::sin(betaL) - std::cos(betaR) / std::sin(betaR));
}

double InverseFold::rulingAngle(double s, Side side) const {
    return side == Side::Left ? m_left.value(s) : m_right.value(s);
}

void InverseFold::evaluate(double s, double& alpha, double& alphaRate, double& torsion) const {
    // Cubic Hermite in ln|sin α| between grid nodes, using the exact derivative at the nodes.
    const int intervals = static_cast<int>(m_logSin.size()) - 1;
    const double clamped = std::clamp(s, 0.0, m_step * intervals);
    const int k = std::min(static_cast<int>(clamped / m_step), intervals - 1);
    const double t = (clamped - k * m_step) / m_step;
    const double t2 = t * t, t3 = t2 * t;
    const double logSin = (2 * t3 - 3 * t2 + 1) * m_logSin[k] +
                          (t3 - 2 * t2 + t) * m_step * m_rate[k] +
                          (-2 * t3 + 3 * t2) * m_logSin[k + 1] + (t3 - t2) * m_step * m_rate[k + 1];
    // Infeasible rulings (|sin α| >= 1) are reported by the caller; keep the fold just below π.
    const double sinAlpha = std::min(std::exp(logSin), 1.0 - 1e-12);
    alpha = m_sign * std::asin(sinAlpha);
    const double betaL = m_left.value(clamped);
    const double betaR = m_right.value(clamped);
    const double cotL = std::cos(betaL) / std::sin(betaL);
    const double cotR = std::cos(betaR) / std::sin(betaR);
    const double scale = 0.5 * m_pattern->creaseCurvature().value(clamped) * std::tan(alpha);
    alphaRate = scale * (cotL - cotR);
    torsion = scale * (cotL + cotR);
}

FoldParameters InverseFold::toFoldParameters(int controlPoints) const {
    ROTAFOLD_ASSERT(controlPoints >= 1, "need at least one control point");
    FoldParameters fold;
    fold.foldAngle.resize(controlPoints);
    fold.torsion.resize(controlPoints);
    const double length = m_pattern->creaseLength();
    for (int j = 0; j < controlPoints; ++j) {
        const double s = controlPoints == 1 ? 0.0 : length * j / (controlPoints - 1);
        double alpha = 0.0, alphaRate = 0.0, torsion = 0.0;
        evaluate(s, alpha, alphaRate, torsion);
        fold.foldAngle[j] = 2.0 * alpha;
        fold.torsion[j] = torsion;
    }
    return fold;
}

// ============================================================ builder

struct SegmentBuilder::SampleAngles {
    double alpha = 0.0, alphaRate = 0.0, torsion = 0.0;
    double cosAlpha = 1.0, sinAlpha = 0.0;
    // βL and βR as cosine and sine (90° by default).
    double cosLeft = 0.0, sinLeft = 1.0, cosRight = 0.0, sinRight = 1.0;
};

SegmentBuilder::SegmentBuilder(CreasePattern pattern, Sampling sampling)
    : m_pattern(std::move(pattern)), m_sampling(sampling) {
    m_sampling.validate();
    m_substeps = integrationSubsteps(m_sampling);
    m_flat = sampleFlatCrease(m_pattern, m_sampling.creaseSamples, m_substeps);
    // The same nodes as integrateFrenet() over each crease interval takes, bit for bit.
    const int n = m_sampling.creaseSamples;
    const double h = m_pattern.creaseLength() / (n - 1);
    m_nodeArcLength.reserve(2 * static_cast<std::size_t>(n - 1) * m_substeps);
    m_stepLength.reserve(static_cast<std::size_t>(n - 1) * m_substeps);
    for (int i = 1; i < n; ++i) {
        const double s0 = (i - 1) * h;
        const double step = (i * h - s0) / m_substeps;
        for (int k = 0; k < m_substeps; ++k) {
            m_stepLength.push_back(step);
            m_nodeArcLength.push_back(s0 + k * step + kMagnusNode1 * step);
            m_nodeArcLength.push_back(s0 + k * step + kMagnusNode2 * step);
        }
    }
    m_midpointArcLength.resize(n - 1);
    for (int i = 0; i + 1 < n; ++i) {
        m_midpointArcLength[i] = (i + 0.5) * h;
    }
    m_nodeCurvature.resize(m_nodeArcLength.size());
    for (std::size_t j = 0; j < m_nodeArcLength.size(); ++j) {
        m_nodeCurvature[j] = m_pattern.creaseCurvature().value(m_nodeArcLength[j]);
    }
}

SegmentShape SegmentBuilder::build(const FoldParameters& fold, const BuildOptions& options) const {
    SegmentShape shape;
    build(fold, options, shape);
    return shape;
}

void SegmentBuilder::build(const FoldParameters& fold, const BuildOptions& options,
                           SegmentShape& shape) const {
    fold.validate();
    const double length = m_pattern.creaseLength();
    const Pchip rho(fold.foldAngle, length);
    const Pchip tau(fold.torsion, length);
    std::optional<Pchip> directionRho, directionTau;
    if (options.flatLimitDirection) {
        options.flatLimitDirection->validate();
        directionRho.emplace(options.flatLimitDirection->foldAngle, length);
        directionTau.emplace(options.flatLimitDirection->torsion, length);
    }
    const RulingFormula formula = options.rulingFormula;
    // κ and τ at the Gauss nodes of the Frenet integration (no derivative needed there).
    auto foldAtNodes = [&](const std::vector<double>& arcLength,
                           const std::vector<double>& curvature2d, std::vector<double>& kappa,
                           std::vector<double>& torsion) {
        thread_local std::vector<double> foldAngle;  // per thread: builds run concurrently
        foldAngle.resize(arcLength.size());
        Pchip::valuesAt(rho, tau, arcLength.data(), arcLength.size(), foldAngle.data(),
                        torsion.data());
        foldedCurvature(curvature2d.data(), foldAngle.data(), arcLength.size(), kappa.data());
    };
    // The angles at the crease samples, in passes over all of them: one sample's chain (PCHIP,
    // sine and cosine, κ sin α, a square root and a division per side) is ~100 cycles long and in
    // one loop the processor overlapped about two samples; a pass's short iterations overlap many.
    auto anglesAtSamples = [&](const std::vector<double>& arcLength,
                               const std::vector<double>& curvature2d,
                               std::vector<SampleAngles>& samples) {
        const std::size_t count = arcLength.size();
        for (std::size_t i = 0; i < count; ++i) {
            SampleAngles& angles = samples[i];
            double rhoValue = 0.0, rhoRate = 0.0;
            rho.evaluate(arcLength[i], rhoValue, rhoRate);
            angles.alpha = 0.5 * rhoValue;
            angles.alphaRate = 0.5 * rhoRate;
            angles.torsion = tau.value(arcLength[i]);
        }
        for (std::size_t i = 0; i < count; ++i) {
            SampleAngles& angles = samples[i];
            sinCosHalfTurn(angles.alpha, angles.sinAlpha, angles.cosAlpha);
        }
        // K = κ sin α and the numerators of cot βL, cot βR per sample; none where the rulings are
        // free (90° on both sides, the default of SampleAngles).
        struct CotangentTerms {
            double k, left, right;
            bool free;
        };
        thread_local std::vector<CotangentTerms> terms;  // per thread: builds run concurrently
        terms.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
            const SampleAngles& angles = samples[i];
            double k = 0.0, rate = 0.0, torsion = 0.0;
            // Flat here, and not twisted: the rulings are the limit along the approach (§2.3). A
            // torsion at a flat sample is no such limit — cot β = (α' ± τ)/(κ sin α) → ±∞, the
            // rulings turn tangent to the crease (§2.4) and the frame is reported invalid below.
            if (std::abs(angles.sinAlpha) < kFlatSinAlpha &&
                std::abs(angles.torsion) < kStraightTolerance) {
                if (!directionRho) {
                    terms[i].free = true;  // 90° on both sides
                    continue;
                }
                // Limit along (α, τ) = ε·(a, t), ε → 0: cot β → (a' ± t)/(κ2D a).
                double a = 0.0, aRate = 0.0;
                directionRho->evaluate(arcLength[i], a, aRate);
                k = curvature2d[i] * 0.5 * a;
                rate = 0.5 * aRate;
                torsion = directionTau->value(arcLength[i]);
            } else {
                // κ sin α with κ = κ2D / cos α
                k = curvature2d[i] * angles.sinAlpha / angles.cosAlpha;
                rate = angles.alphaRate;
                torsion = angles.torsion;
            }
            if (formula == RulingFormula::TorsionSignFlipped) {
                torsion = -torsion;
            } else if (formula == RulingFormula::FoldRateSignFlipped) {
                rate = -rate;
            }
            // cot βL = (α' + τ)/(κ sin α),  cot βR = (τ − α')/(κ sin α)   (§1.7)
            terms[i] = {k, rate + torsion, torsion - rate, false};
        }
        for (std::size_t i = 0; i < count; ++i) {
            if (terms[i].free) {
                continue;
            }
            SampleAngles& angles = samples[i];
            rulingAngleFrom(terms[i].k, terms[i].left, angles.cosLeft, angles.sinLeft);
            rulingAngleFrom(terms[i].k, terms[i].right, angles.cosRight, angles.sinRight);
        }
    };
    assemble(foldAtNodes, anglesAtSamples, shape, options.rulingsOnly);
    rho.valuesAt(m_midpointArcLength.data(), m_midpointArcLength.size(),
                 shape.foldAngleMidpoint.data());
}

SegmentShape SegmentBuilder::buildFromRulings(const RulingParameters& rulings) const {
    const InverseFold inverse(m_pattern, rulings,
                              (m_sampling.creaseSamples - 1) * kInverseGridPerInterval);
    auto foldAtNodes = [&](const std::vector<double>& arcLength,
                           const std::vector<double>& curvature2d, std::vector<double>& kappa,
                           std::vector<double>& torsion) {
        for (std::size_t node = 0; node < arcLength.size(); ++node) {
            double alpha = 0.0, alphaRate = 0.0;
            inverse.evaluate(arcLength[node], alpha, alphaRate, torsion[node]);
            kappa[node] = curvature2d[node] / cosHalfTurn(alpha);
        }
    };
    auto anglesAtSamples = [&](const std::vector<double>& arcLength,
                               const std::vector<double>& /*curvature2d*/,
                               std::vector<SampleAngles>& samples) {
        for (std::size_t i = 0; i < arcLength.size(); ++i) {
            SampleAngles& angles = samples[i];
            const double s = arcLength[i];
            inverse.evaluate(s, angles.alpha, angles.alphaRate, angles.torsion);
            sinCosHalfTurn(angles.alpha, angles.sinAlpha, angles.cosAlpha);
            const double betaLeft = inverse.rulingAngle(s, Side::Left);
            const double betaRight = inverse.rulingAngle(s, Side::Right);
            angles.cosLeft = std::cos(betaLeft);
            angles.sinLeft = std::sin(betaLeft);
            angles.cosRight = std::cos(betaRight);
            angles.sinRight = std::sin(betaRight);
        }
    };
    SegmentShape shape;
    assemble(foldAtNodes, anglesAtSamples, shape);
    shape.foldInfeasible = inverse.infeasible();
    for (std::size_t i = 0; i < m_midpointArcLength.size(); ++i) {
        double alpha = 0.0, alphaRate = 0.0, torsion = 0.0;
        inverse.evaluate(m_midpointArcLength[i], alpha, alphaRate, torsion);
        shape.foldAngleMidpoint[i] = 2.0 * alpha;
    }
    return shape;
}

namespace {

// ---- The stages of a build (SegmentBuilder::assemble) ------------------------------------------

// Empties what the stages append to. The per-sample arrays are only resized: every field of them
// is written again, so a rebuild into the same shape constructs no rulings (building 2n fresh
// ones was a twentieth of a rebuild).
void prepareShape(const CreasePattern& pattern, const FlatCrease& flat, int n,
                  SegmentShape& shape) {
    shape.clearMesh();
    shape.creaseSampleCount = n;
    shape.arcLength = flat.arcLength;
    shape.curvature2d = flat.curvature;
    shape.foldAngle.resize(n);
    shape.torsion.resize(n);
    shape.frames.resize(n);
    shape.surfaceNormalLeft.resize(n);
    shape.surfaceNormalRight.resize(n);
    shape.rulingsLeft.resize(n);
    shape.rulingsRight.resize(n);
    shape.foldAngleMidpoint.resize(n - 1);
    shape.vertices2d.reserve(3 * n + 8);
    shape.vertices3d.reserve(3 * n + 8);
    shape.vertexKinds.reserve(3 * n + 8);
    shape.faces.reserve(2 * n + 4);
    shape.faceVertexIndices.reserve(8 * n + 4 * pattern.loop().points.size());
}

// The 3D crease: κ = κ2D / cos α with the torsion τ (MATH.md §1.4, §3.2), at the same s-samples
// and with the same Magnus-4 steps as the 2D crease (their nodes and κ2D there are cached by the
// builder). First κ and τ at every node, then every step's increment, then the steps: the first
// two have independent iterations (vectorised in pairs), only the last the frame products that
// depend on each other.
template <class FoldAtNodes>
void integrateCrease(FoldAtNodes&& foldAtNodes, const std::vector<double>& nodeArcLength,
                     const std::vector<double>& nodeCurvature,
                     const std::vector<double>& stepLength, int substeps, const FlatCrease& flat,
                     const CreasePattern& pattern, SegmentShape& shape) {
    const int n = shape.creaseSampleCount;
    // Per-thread scratch arrays: builds run concurrently (motion evaluation) and reuse them.
    thread_local std::vector<double> nodeKappa, nodeTau;
    thread_local std::vector<MagnusIncrementPair> increments;
    const std::size_t nodes = nodeArcLength.size();
    nodeKappa.resize(nodes);
    nodeTau.resize(nodes);
    foldAtNodes(nodeArcLength, nodeCurvature, nodeKappa, nodeTau);
    increments.resize((stepLength.size() + 1) / 2);
    magnus4Increments(stepLength.data(), nodeKappa.data(), nodeTau.data(), stepLength.size(),
                      increments.data());
    FrenetFrame state;
    {
        const Eigen::Vector2d& t0 = flat.tangent[0];
        const Eigen::Vector2d& n0 = flat.normal[0];
        state.position << flat.position[0], 0.0;
        state.frame << t0.x(), n0.x(), 0.0, t0.y(), n0.y(), 0.0, 0.0, 0.0, 1.0;
    }
    std::vector<double>& vertexSigma = shape.vertexSigma;
    vertexSigma.reserve(3 * n + 8);
    // Vertices 0..n−1 are the crease samples; the last 2D one was snapped onto the rim, the 3D
    // end keeps its integrated position.
    shape.vertices2d.assign(flat.position.begin(), flat.position.end());
    shape.vertices3d.resize(n);
    shape.vertexKinds.assign(n, VertexKind::Crease);
    vertexSigma.assign(n, std::numeric_limits<double>::quiet_NaN());
    shape.frames[0] = state.frame;
    shape.vertices3d[0] = state.position;
    applyMagnusIncrements(state, increments.data(), n - 1, substeps, shape.frames.data() + 1,
                          shape.vertices3d.data() + 1);
    vertexSigma[0] = 0.0;  // the apex; B+ sees it at σ = P
    vertexSigma[n - 1] = pattern.creaseEndSigma();
}

// The rulings (MATH.md §1.7, §3.3) and their clipping against the outline (§2.6, §3.4). The
// angles first, `anglesAtSamples(arcLength, curvature2d, angles)` at every sample at once, as for
// the crease's nodes.
template <class Angles, class AnglesAtSamples>
void placeRulings(AnglesAtSamples&& anglesAtSamples, const CreasePattern& pattern,
                  const FlatCrease& flat, SegmentShape& shape) {
    const int n = shape.creaseSampleCount;
    const BoundaryLoop& loop = pattern.loop();
    std::vector<double>& vertexSigma = shape.vertexSigma;
    thread_local std::vector<Angles> sampleAngles;
    sampleAngles.assign(n, Angles{});
    anglesAtSamples(shape.arcLength, shape.curvature2d, sampleAngles);
    // Room for every ruling end after the crease samples, written in place and trimmed after:
    // four push_backs per ruling were a twentieth of a rebuild.
    std::size_t end = shape.vertices2d.size();
    shape.vertices2d.resize(end + 2 * n);
    shape.vertices3d.resize(end + 2 * n);
    shape.vertexKinds.resize(end + 2 * n, VertexKind::RulingEnd);
    vertexSigma.resize(end + 2 * n);
    for (int i = 0; i < n; ++i) {
        const Angles& angles = sampleAngles[i];
        shape.foldAngle[i] = 2.0 * angles.alpha;
        shape.torsion[i] = angles.torsion;
        const Eigen::Matrix3d& frame = shape.frames[i];
        const Eigen::Vector3d tangent = frame.col(0);
        const double cosAlpha = angles.cosAlpha, sinAlpha = angles.sinAlpha;
        const Eigen::Vector3d dLeft = cosAlpha * frame.col(1) + sinAlpha * frame.col(2);
        const Eigen::Vector3d dRight = -cosAlpha * frame.col(1) + sinAlpha * frame.col(2);
        shape.surfaceNormalLeft[i] = cosAlpha * frame.col(2) - sinAlpha * frame.col(1);
        shape.surfaceNormalRight[i] = cosAlpha * frame.col(2) + sinAlpha * frame.col(1);
        const Eigen::Vector2d& t2 = flat.tangent[i];
        const Eigen::Vector2d& n2 = flat.normal[i];
        for (Side side : {Side::Left, Side::Right}) {
            const bool left = side == Side::Left;
            Ruling& ruling = left ? shape.rulingsLeft[i] : shape.rulingsRight[i];
            ruling.cosAngle = left ? angles.cosLeft : angles.cosRight;
            ruling.sinAngle = left ? angles.sinLeft : angles.sinRight;
            const double c = ruling.cosAngle, sn = ruling.sinAngle;
            ruling.tangent = sn < kTangentSin;
            ruling.direction2d =
                left ? Eigen::Vector2d(c * t2 + sn * n2) : Eigen::Vector2d(c * t2 - sn * n2);
            ruling.direction3d = c * tangent + sn * (left ? dLeft : dRight);
            const Eigen::Vector2d& origin = flat.position[i];
            const std::optional<RayHit> hit = pattern.castRay(origin, ruling.direction2d);
            bool inside = hit.has_value();
            if (inside && (i == 0 || i == n - 1)) {
                // The crease point is on the outline: the ruling exists only if it points inwards.
                const double probe = std::min(0.5 * hit->distance, 1e-3);
                inside = pattern.contains(origin + probe * ruling.direction2d);
            }
            if (inside) {
                ruling.length = hit->distance;
                ruling.endLabel = hit->label;
                ruling.endSigma = hit->sigma;
                ruling.endEdge = hit->edge;
                ruling.endVertex = static_cast<int>(end);
                shape.vertices2d[end] = origin + ruling.length * ruling.direction2d;
                shape.vertices3d[end] = shape.vertices3d[i] + ruling.length * ruling.direction3d;
                vertexSigma[end] = ruling.endSigma;
                ++end;
            } else {
                ruling.length = 0.0;
                ruling.endLabel.reset();
                ruling.endEdge = -1;
                ruling.endVertex = i;
                if (i == 0) {
                    ruling.endSigma = left ? loop.perimeter : 0.0;
                } else if (i == n - 1) {
                    ruling.endSigma = pattern.creaseEndSigma();
                } else {
                    // An interior crease point always sees the outline; keep the order intact.
                    const auto& previous =
                        left ? shape.rulingsLeft[i - 1] : shape.rulingsRight[i - 1];
                    ruling.endSigma = previous.endSigma;
                }
            }
        }
    }
    shape.vertices2d.resize(end);
    shape.vertices3d.resize(end);
    shape.vertexKinds.resize(end);
    vertexSigma.resize(end);
}

// The faces (MATH.md §3.6): a start fill, the ruling faces of each interval, an end fill, on
// both sides. Outline corners are created by the first face that contains them.
class FaceAssembler {
public:
    FaceAssembler(const CreasePattern& pattern, const FlatCrease& flat, SegmentShape& shape)
        : m_pattern(pattern),
          m_flat(flat),
          m_shape(shape),
          m_loop(pattern.loop()),
          m_cornerVertex(scratch().cornerVertex),
          m_corners(scratch().corners),
          m_polygon(scratch().polygon),
          m_unique(scratch().unique) {
        m_cornerVertex.assign(m_loop.points.size(), -1);
    }

    void build() {
        const int n = m_shape.creaseSampleCount;
        const double perimeter = m_loop.perimeter;
        const double endSigma = m_pattern.creaseEndSigma();
        const auto& left = m_shape.rulingsLeft;
        const auto& right = m_shape.rulingsRight;
        {
            const DevelopmentMap map = developmentOfRuling(0, Side::Left);
            m_polygon = {0, left[0].endVertex};
            appendCorners(left[0].endSigma, perimeter);
            addFace(Side::Left, FaceKind::StartFill, 0, &map);
        }
        {
            const DevelopmentMap map = developmentOfRuling(0, Side::Right);
            m_polygon = {0};
            appendCorners(0.0, right[0].endSigma);
            m_polygon.push_back(right[0].endVertex);
            addFace(Side::Right, FaceKind::StartFill, 0, &map);
        }
        for (int i = 0; i + 1 < n; ++i) {
            if (onOneEdge(left[i], left[i + 1])) {
                addQuad(Side::Left, i, i, i + 1, left[i + 1].endVertex, left[i].endVertex);
            } else {
                m_polygon = {i, i + 1, left[i + 1].endVertex};
                appendCorners(left[i + 1].endSigma, left[i].endSigma);
                m_polygon.push_back(left[i].endVertex);
                addFace(Side::Left, FaceKind::Ruling, i, nullptr);
            }
            if (onOneEdge(right[i], right[i + 1])) {
                addQuad(Side::Right, i, i, right[i].endVertex, right[i + 1].endVertex, i + 1);
            } else {
                m_polygon = {i, right[i].endVertex};
                appendCorners(right[i].endSigma, right[i + 1].endSigma);
                m_polygon.push_back(right[i + 1].endVertex);
                m_polygon.push_back(i + 1);
                addFace(Side::Right, FaceKind::Ruling, i, nullptr);
            }
        }
        {
            const DevelopmentMap map = developmentOfRuling(n - 1, Side::Left);
            m_polygon = {n - 1};
            appendCorners(endSigma, left[n - 1].endSigma);
            m_polygon.push_back(left[n - 1].endVertex);
            addFace(Side::Left, FaceKind::EndFill, n - 1, &map);
        }
        {
            const DevelopmentMap map = developmentOfRuling(n - 1, Side::Right);
            m_polygon = {n - 1, right[n - 1].endVertex};
            appendCorners(right[n - 1].endSigma, endSigma);
            addFace(Side::Right, FaceKind::EndFill, n - 1, &map);
        }
    }

private:
    // Tangent-plane development of ruling j's face, for the planar fills (§3.6).
    DevelopmentMap developmentOfRuling(int j, Side side) const {
        DevelopmentMap map;
        const Eigen::Matrix3d& frame = m_shape.frames[j];
        const double alpha = 0.5 * m_shape.foldAngle[j];
        const Eigen::Vector3d bAxis =
            side == Side::Left
                ? Eigen::Vector3d(std::cos(alpha) * frame.col(1) + std::sin(alpha) * frame.col(2))
                : Eigen::Vector3d(std::cos(alpha) * frame.col(1) - std::sin(alpha) * frame.col(2));
        // C = X_j + a T_j + b d_L (left) or X_j + a T_j − b d_R (right), a, b in the (t, n2) frame.
        Eigen::Matrix<double, 3, 2> linear;
        linear.col(0) = frame.col(0);
        linear.col(1) = bAxis;
        Eigen::Matrix2d flatFrame;
        flatFrame.col(0) = m_flat.tangent[j];
        flatFrame.col(1) = m_flat.normal[j];
        const Eigen::Matrix<double, 3, 2> toFolded = linear * flatFrame.transpose();
        map.rotation.leftCols<2>() = toFolded;
        map.rotation.col(2) = toFolded.col(0).cross(toFolded.col(1));
        map.translation = m_shape.vertices3d[j] - toFolded * m_flat.position[j];
        return map;
    }

    // The polygon m_polygon as a face: repeated vertices dropped, new outline corners placed by
    // `fillMap` (a fill), the tangent plane of the interval's ruling (fewer than 3 crease or
    // ruling vertices) or the rigid best fit of the face's vertices.
    void addFace(Side side, FaceKind kind, int interval, const DevelopmentMap* fillMap) {
        // Drop repeated consecutive vertices (a zero-length ruling's end is its crease vertex).
        m_unique.clear();
        for (int v : m_polygon) {
            if (v < 0) {
                m_unique.push_back(v);  // an outline corner to insert, encoded as -(loop index + 1)
            } else if (m_unique.empty() || m_unique.back() != v) {
                m_unique.push_back(v);
            }
        }
        while (m_unique.size() > 1 && m_unique.front() == m_unique.back()) {
            m_unique.pop_back();
        }
        if (m_unique.size() < 3) {
            return;
        }
        bool hasNewCorner = false;
        for (int v : m_unique) {
            hasNewCorner = hasNewCorner || (v < 0 && m_cornerVertex[-(v + 1)] < 0);
        }
        DevelopmentMap map;
        if (hasNewCorner) {
            int baseCount = 0;
            for (int v : m_unique) {
                baseCount += v >= 0 ? 1 : 0;
            }
            if (fillMap) {
                map = *fillMap;
            } else if (baseCount < 3) {
                map = developmentOfRuling(interval, side);
            } else {
                // Rigid best fit (Kabsch) of the face's flat vertices onto their 3D images.
                Eigen::Matrix3Xd flat(3, m_unique.size()), folded(3, m_unique.size());
                int count = 0;
                for (int v : m_unique) {
                    if (v >= 0) {
                        flat.col(count) << m_shape.vertices2d[v], 0.0;
                        folded.col(count) = m_shape.vertices3d[v];
                        ++count;
                    }
                }
                const Eigen::Matrix4d fit =
                    Eigen::umeyama(flat.leftCols(count), folded.leftCols(count), false);
                map.rotation = fit.topLeftCorner<3, 3>();
                map.translation = fit.topRightCorner<3, 1>();
            }
        }
        Face face;
        face.side = side;
        face.kind = kind;
        face.interval = interval;
        face.firstIndex = static_cast<int>(m_shape.faceVertexIndices.size());
        face.vertexCount = static_cast<int>(m_unique.size());
        for (int v : m_unique) {
            if (v < 0) {
                const int corner = -(v + 1);
                if (m_cornerVertex[corner] < 0) {
                    m_cornerVertex[corner] = static_cast<int>(m_shape.vertices2d.size());
                    m_shape.vertices2d.push_back(m_loop.points[corner]);
                    m_shape.vertices3d.push_back(map.apply(m_loop.points[corner]));
                    m_shape.vertexKinds.push_back(VertexKind::Corner);
                    m_shape.vertexSigma.push_back(m_loop.sigma[corner]);
                }
                v = m_cornerVertex[corner];
            }
            m_shape.faceVertexIndices.push_back(v);
        }
        m_shape.faces.push_back(std::move(face));
    }

    void appendCorners(double from, double to) {
        m_pattern.cornersBetween(from, to, m_corners);
        for (int corner : m_corners) {
            m_polygon.push_back(-(corner + 1));
        }
    }

    // The usual ruling face: both rulings end on the same outline edge, so no corner lies
    // between their ends and neither end is its crease vertex; the quad needs none of addFace's
    // checks.
    void addQuad(Side side, int interval, int a, int b, int c, int d) {
        Face face;
        face.side = side;
        face.kind = FaceKind::Ruling;
        face.interval = interval;
        face.firstIndex = static_cast<int>(m_shape.faceVertexIndices.size());
        face.vertexCount = 4;
        // Into reserved memory (an initializer-list insert was a call per quad).
        for (int v : {a, b, c, d}) {
            m_shape.faceVertexIndices.push_back(v);
        }
        m_shape.faces.push_back(face);
    }

    static bool onOneEdge(const Ruling& first, const Ruling& second) {
        return first.endEdge >= 0 && first.endEdge == second.endEdge;
    }

    const CreasePattern& m_pattern;
    const FlatCrease& m_flat;
    SegmentShape& m_shape;
    const BoundaryLoop& m_loop;
    // Per thread and reused by every build (four allocations per build were a fiftieth of it).
    struct Scratch {
        std::vector<int> cornerVertex, corners, polygon, unique;
    };
    static Scratch& scratch() {
        thread_local Scratch perThread;
        return perThread;
    }

    std::vector<int>& m_cornerVertex;  // the vertex of each outline corner, −1 before its face
    std::vector<int>& m_corners;
    std::vector<int>& m_polygon;  // the face being added; corners encoded as -(loop index + 1)
    std::vector<int>& m_unique;   // reused by every face
};

// The boundary creases in 3D (MATH.md §3.7): the mesh vertices on B+ and B−, sorted by u.
void traceBoundaryCreases(const CreasePattern& pattern, SegmentShape& shape) {
    const int n = shape.creaseSampleCount;
    const BoundaryLoop& loop = pattern.loop();
    const double perimeter = loop.perimeter;
    const std::vector<double>& vertexSigma = shape.vertexSigma;
    const double sigmaCornerMinus = loop.sigma[loop.cornerMinus];
    const double sigmaCornerPlus = loop.sigma[loop.cornerPlus];
    constexpr double kOnBoundary = 1e-9;
    // Per thread and reused: an allocation per build was a fiftieth of a rebuild.
    thread_local std::vector<std::pair<double, int>> onLeft, onRight;
    onLeft.assign(1, {0.0, 0});
    onRight.assign(1, {0.0, 0});
    for (int v = n; v < static_cast<int>(vertexSigma.size()); ++v) {
        const double sigma = vertexSigma[v];
        if (sigma <= sigmaCornerMinus + kOnBoundary) {
            onRight.emplace_back(sigma, v);
        }
        if (sigma >= sigmaCornerPlus - kOnBoundary) {
            onLeft.emplace_back(perimeter - sigma, v);
        }
    }
    auto finish = [&](std::vector<std::pair<double, int>>& entries, BoundaryCrease& crease) {
        // Valid rulings on straight boundaries arrive in order already.
        if (!std::is_sorted(entries.begin(), entries.end())) {
            std::sort(entries.begin(), entries.end());
        }
        for (const auto& [u, v] : entries) {
            if (!crease.arcLength.empty() && u - crease.arcLength.back() < kOnBoundary) {
                continue;  // the same outline point reached twice (coincident ends)
            }
            crease.arcLength.push_back(std::max(u, 0.0));
            crease.vertices.push_back(v);
            crease.points.push_back(shape.vertices3d[v]);
        }
    };
    finish(onLeft, shape.leftBoundary);
    finish(onRight, shape.rightBoundary);
}

}  // namespace

// The mode-independent construction (both modes give the fold and the ruling angles along the
// crease), in the stages of MATH.md §3.
template <class FoldAtNodes, class AnglesAtSamples>
void SegmentBuilder::assemble(FoldAtNodes&& foldAtNodes, AnglesAtSamples&& anglesAtSamples,
                              SegmentShape& shape, bool rulingsOnly) const {
    const int n = m_sampling.creaseSamples;
    prepareShape(m_pattern, m_flat, n, shape);
    integrateCrease(foldAtNodes, m_nodeArcLength, m_nodeCurvature, m_stepLength, m_substeps, m_flat,
                    m_pattern, shape);
    placeRulings<SampleAngles>(anglesAtSamples, m_pattern, m_flat, shape);
    if (rulingsOnly) {
        return;  // BuildOptions::rulingsOnly: no faces
    }
    FaceAssembler(m_pattern, m_flat, shape).build();
    traceBoundaryCreases(m_pattern, shape);
}

}  // namespace rotafold
