#include "rotafold/gap.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rotafold/always_inline.h"
#include "rotafold/error.h"

namespace rotafold {

namespace {

// Two levels of bounding spheres over the B− polyline (~120 points at n = 41, ~480 at n = 161):
// spheres over this many segments, and groups of this many spheres. Measured on the bundled
// motion (instructions for the whole evaluation): one level of 8 segments 2.52 G / 3.59 G at
// n = 41 / 161, one level of 4 2.24 G / 3.50 G, two levels 2 × 8 2.26 G / 3.14 G.
constexpr int kChunkSegments = 2;
constexpr int kGroupChunks = 8;

// m·v + t written out. Eigen's fixed-size matrix–vector product is a function call at -O2, and the
// pose optimiser's gap evaluations make millions of them (a sixth of a motion evaluation).
inline Eigen::Vector3d affine(const Eigen::Matrix3d& m, const Eigen::Vector3d& v,
                              const Eigen::Vector3d& t) {
    return {m(0, 0) * v.x() + m(0, 1) * v.y() + m(0, 2) * v.z() + t.x(),
            m(1, 0) * v.x() + m(1, 1) * v.y() + m(1, 2) * v.z() + t.y(),
            m(2, 0) * v.x() + m(2, 1) * v.y() + m(2, 2) * v.z() + t.z()};
}

// Squared distance from p to segment [a, b] and the clamped parameter of the nearest point.
// Written out and forced inline: the pose optimiser calls it tens of millions of times in a
// motion evaluation, and as a call of Eigen expressions it was a fifth of the time.
ROTAFOLD_ALWAYS_INLINE double segmentDistanceSquared(const Eigen::Vector3d& p,
                                                     const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b,
                                                     double inverseLengthSquared,
                                                     double& parameter) {
    const double ex = b.x() - a.x(), ey = b.y() - a.y(), ez = b.z() - a.z();
    const double t =
        ((p.x() - a.x()) * ex + (p.y() - a.y()) * ey + (p.z() - a.z()) * ez) * inverseLengthSquared;
    parameter = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    const double rx = a.x() + parameter * ex - p.x();
    const double ry = a.y() + parameter * ey - p.y();
    const double rz = a.z() + parameter * ez - p.z();
    return rx * rx + ry * ry + rz * rz;
}

// The same with 1/|b − a|² still to find (0 for a degenerate segment).
inline double segmentDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                     const Eigen::Vector3d& b, double& parameter) {
    const double lengthSquared = (b - a).squaredNorm();
    if (!(lengthSquared > 0.0)) {
        parameter = 0.0;
        return (a - p).squaredNorm();
    }
    return segmentDistanceSquared(p, a, b, 1.0 / lengthSquared, parameter);
}

}  // namespace

double pointToPolylineDistance(const Eigen::Vector3d& p,
                               const std::vector<Eigen::Vector3d>& points) {
    ROTAFOLD_ASSERT(!points.empty(), "distance to an empty polyline");
    double best = (p - points.front()).squaredNorm();
    double parameter = 0.0;
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
        best = std::min(best, segmentDistanceSquared(p, points[k], points[k + 1], parameter));
    }
    return std::sqrt(best);
}

GapMetrics measureGap(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                      int samples, GapDefinition definition) {
    GapEvaluator evaluator;
    evaluator.reset(shape, segmentCount, samples, definition);
    evaluator.evaluate(pose);
    return evaluator.metrics();
}

namespace {

// The rigid fits of B− onto B+ turned about the principal axis (d, through c) of B+ by φ:
// x ↦ Rφ (R0 x + t0 − c) + c. Everything they need is a combination of cos φ, sin φ and 1 with
// coefficients from the samples, so a fit costs a few dozen operations (MATH.md §10, seam fit).
class TurnedSeamFits {
public:
    TurnedSeamFits(const Eigen::Matrix3Xd& left, const Eigen::Matrix3Xd& moved,
                   const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
        : m_count(static_cast<double>(left.cols())) {
        const Eigen::Vector3d centre = left.rowwise().mean();
        const Eigen::Matrix3Xd l = left.colwise() - centre;
        const Eigen::Matrix3Xd m = moved.colwise() - centre;
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(l * l.transpose());
        const Eigen::Vector3d d = principal.eigenvectors().col(2);  // the largest spread
        // |Rφ m − l|² summed: Σ|m|² + Σ|l|² − 2(cos φ (A − C) + sin φ B + C) (Rodrigues).
        double a = 0.0, c = 0.0;
        Eigen::Vector3d crossSum = Eigen::Vector3d::Zero();
        for (Eigen::Index k = 0; k < l.cols(); ++k) {
            a += l.col(k).dot(m.col(k));
            c += l.col(k).dot(d) * m.col(k).dot(d);
            crossSum += m.col(k).cross(l.col(k));
        }
        m_squares = l.squaredNorm() + m.squaredNorm();
        m_cosTerm = a - c;
        m_sinTerm = d.dot(crossSum);
        m_constTerm = c;
        // Rφ R0 = cos φ (R0 − d dᵀR0) + sin φ [d]× R0 + d dᵀ R0, and the translation likewise.
        const Eigen::Matrix3d along = d * d.transpose();
        Eigen::Matrix3d cross;
        cross << 0.0, -d.z(), d.y(), d.z(), 0.0, -d.x(), -d.y(), d.x(), 0.0;
        m_rotationCos = rotation - along * rotation;
        m_rotationSin = cross * rotation;
        m_rotationConst = along * rotation;
        const Eigen::Vector3d w = translation - centre;
        m_translationCos = w - along * w;
        m_translationSin = d.cross(w);
        m_translationConst = along * w + centre;
    }

    void motionAt(double phi, Eigen::Matrix3d& r, Eigen::Vector3d& t) const {
        const double cosPhi = std::cos(phi), sinPhi = std::sin(phi);
        r = cosPhi * m_rotationCos + sinPhi * m_rotationSin + m_rotationConst;
        t = cosPhi * m_translationCos + sinPhi * m_translationSin + m_translationConst;
    }

    struct Screw {
        double rms, turn, shift;
    };
    Screw at(double phi) const {
        const double squares =
            m_squares - 2.0 * (std::cos(phi) * m_cosTerm + std::sin(phi) * m_sinTerm + m_constTerm);
        Eigen::Matrix3d r;
        Eigen::Vector3d t;
        motionAt(phi, r, t);
        Screw screw{std::sqrt(std::max(0.0, squares) / m_count), 0.0, 0.0};
        screw.turn = std::acos(std::clamp(0.5 * (r.trace() - 1.0), -1.0, 1.0));
        // The axis from the skew part (2 sin(turn) long); near a half turn or no turn it
        // vanishes and Eigen's angle–axis finds the axis instead.
        const Eigen::Vector3d skew(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
        const double length = skew.norm();
        const Eigen::Vector3d axis =
            length > 1e-6 ? Eigen::Vector3d(skew / length) : Eigen::AngleAxisd(r).axis();
        screw.shift = std::abs(axis.dot(t));  // Chasles: the part along the axis
        return screw;
    }

private:
    double m_count;
    double m_squares = 0.0, m_cosTerm = 0.0, m_sinTerm = 0.0, m_constTerm = 0.0;
    Eigen::Matrix3d m_rotationCos, m_rotationSin, m_rotationConst;
    Eigen::Vector3d m_translationCos, m_translationSin, m_translationConst;
};

// The φ in (−π, π] that minimises `objective` (a function of the turn about the crease line):
// a scan in 5° steps from φ = 0 (which wins ties), then golden sections around the best step.
template <class Objective>
double minimiseOverTurn(Objective&& objective) {
    constexpr int kSteps = 72;
    constexpr double kStep = 2.0 * std::numbers::pi / kSteps;
    double bestPhi = 0.0, best = objective(0.0);
    for (int k = 1; k < kSteps; ++k) {
        const double phi = k <= kSteps / 2 ? k * kStep : (k - kSteps) * kStep;
        const double value = objective(phi);
        if (value < best) {
            best = value;
            bestPhi = phi;
        }
    }
    constexpr double kGolden = 0.6180339887498949;
    double low = bestPhi - kStep, high = bestPhi + kStep;
    double x1 = high - kGolden * (high - low), x2 = low + kGolden * (high - low);
    double f1 = objective(x1), f2 = objective(x2);
    for (int iteration = 0; iteration < 40 && high - low > 1e-9; ++iteration) {
        if (f1 <= f2) {
            high = x2;
            x2 = x1;
            f2 = f1;
            x1 = high - kGolden * (high - low);
            f1 = objective(x1);
        } else {
            low = x1;
            x1 = x2;
            f1 = f2;
            x2 = low + kGolden * (high - low);
            f2 = objective(x2);
        }
    }
    return std::min(f1, f2) < best ? (f1 <= f2 ? x1 : x2) : bestPhi;
}

}  // namespace

SeamFit fitSeam(const SegmentShape& shape, int samples, double symmetryTurn, double turnWeight) {
    if (samples < 3) {
        throw InvalidInputError(
            "the seam bound needs at least three samples along the boundary "
            "crease (" +
            std::to_string(samples) + " requested)");
    }
    if (shape.leftBoundary.points.empty() || shape.rightBoundary.points.empty()) {
        throw InvalidInputError("a boundary crease of the segment is empty; rebuild the segment");
    }
    const double length = shape.leftBoundary.arcLength.back();
    Eigen::Matrix3Xd left(3, samples), right(3, samples);
    for (int k = 0; k < samples; ++k) {
        const double u = length * k / (samples - 1);
        left.col(k) = shape.leftBoundary.pointAt(u);
        right.col(k) = shape.rightBoundary.pointAt(u);
    }
    return fitSeam(left, right, symmetryTurn, turnWeight);
}

SeamFit fitSeam(const Eigen::Matrix3Xd& left, const Eigen::Matrix3Xd& right, double symmetryTurn,
                double turnWeight) {
    if (left.cols() < 3 || right.cols() != left.cols()) {
        throw InvalidInputError(
            "the seam fit needs at least three samples of each boundary crease, as many of one as "
            "of the other");
    }
    const Eigen::Matrix4d fit = Eigen::umeyama(right, left, false);
    const Eigen::Matrix3d rotation = fit.topLeftCorner<3, 3>();
    const Eigen::Vector3d translation = fit.topRightCorner<3, 1>();
    const Eigen::Matrix3Xd moved = (rotation * right).colwise() + translation;
    SeamFit seam;
    seam.rms = std::sqrt((moved - left).colwise().squaredNorm().mean());

    // The fits turned about B+'s principal axis. Each objective is minimised by a scan in 5°
    // steps (φ = 0, Kabsch's own, first: it wins ties), then golden sections around the best
    // step.
    const TurnedSeamFits turned(left, moved, rotation, translation);
    constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
    auto turnPenalty = [&](const TurnedSeamFits::Screw& screw) {
        const double turnError = (screw.turn - symmetryTurn) * kDegreesPerRadian;
        return screw.shift + turnWeight * turnError * turnError;
    };
    // How far from closed: the RMS of the turned fit counted too (for the searches).
    const double closureAngle = minimiseOverTurn([&](double phi) {
        const TurnedSeamFits::Screw screw = turned.at(phi);
        return screw.rms + turnPenalty(screw);
    });
    // The screw reported: among the fits as good as Kabsch's (straight creases: all of them).
    const double reportedAngle = minimiseOverTurn([&](double phi) {
        const TurnedSeamFits::Screw screw = turned.at(phi);
        return screw.rms > seam.rms + kSeamFitNoise ? std::numeric_limits<double>::infinity()
                                                    : turnPenalty(screw);
    });
    const TurnedSeamFits::Screw closest = turned.at(closureAngle);
    seam.closure = closest.rms + turnPenalty(closest);
    const TurnedSeamFits::Screw reported = turned.at(reportedAngle);
    seam.turn = reported.turn;
    seam.shift = reported.shift;
    turned.motionAt(reportedAngle, seam.rotation, seam.translation);
    return seam;
}

void GapEvaluator::reset(const SegmentShape& shape, int segmentCount, int samples,
                         GapDefinition definition) {
    if (samples < 2) {
        throw InvalidInputError("the gap needs at least two samples along the boundary crease (" +
                                std::to_string(samples) + " requested)");
    }
    if (segmentCount < 1) {
        throw InvalidInputError("the gap needs at least one segment");
    }
    if (shape.leftBoundary.points.empty() || shape.rightBoundary.points.empty()) {
        throw InvalidInputError("a boundary crease of the segment is empty; rebuild the segment");
    }
    m_segmentCount = segmentCount;
    m_definition = definition;
    const double length = shape.leftBoundary.arcLength.back();
    m_arcLength.resize(samples);
    m_left.resize(samples);
    m_rightAtSamples.resize(samples);
    for (int k = 0; k < samples; ++k) {
        const double u = length * k / (samples - 1);
        m_arcLength[k] = u;
        m_left[k] = shape.leftBoundary.pointAt(u);
        m_rightAtSamples[k] = shape.rightBoundary.pointAt(u);
    }
    m_rightPolyline = shape.rightBoundary.points;
    const int pointCount = static_cast<int>(m_rightPolyline.size());
    // Bounding spheres of runs of polyline points (centre: the middle of their box).
    auto sphereOver = [&](int firstPoint, int lastPoint) {
        Chunk chunk;
        Eigen::Vector3d lower = m_rightPolyline[firstPoint], upper = lower;
        for (int k = firstPoint; k <= lastPoint; ++k) {
            lower = lower.cwiseMin(m_rightPolyline[k]);
            upper = upper.cwiseMax(m_rightPolyline[k]);
        }
        chunk.centre = 0.5 * (lower + upper);
        for (int k = firstPoint; k <= lastPoint; ++k) {
            chunk.radius = std::max(chunk.radius, (m_rightPolyline[k] - chunk.centre).norm());
        }
        return chunk;
    };
    m_chunks.clear();
    for (int first = 0; first == 0 || first < pointCount - 1; first += kChunkSegments) {
        Chunk chunk = sphereOver(first, std::min(first + kChunkSegments, pointCount - 1));
        chunk.first = first;
        chunk.last = std::min(first + kChunkSegments, pointCount - 1);
        m_chunks.push_back(chunk);
    }
    // A second level: groups of chunks, so that a sample far from most of the crease tests a
    // few group spheres instead of every chunk sphere.
    m_groups.clear();
    const auto chunkCount = static_cast<int>(m_chunks.size());
    for (int first = 0; first < chunkCount; first += kGroupChunks) {
        const int last = std::min(first + kGroupChunks, chunkCount);
        Chunk group = sphereOver(m_chunks[first].first, m_chunks[last - 1].last);
        group.first = first;
        group.last = last;
        m_groups.push_back(group);
    }
    m_inverseLengthSquared.assign(std::max(pointCount - 1, 0), 0.0);
    for (int k = 0; k + 1 < pointCount; ++k) {
        const double lengthSquared = (m_rightPolyline[k + 1] - m_rightPolyline[k]).squaredNorm();
        m_inverseLengthSquared[k] = lengthSquared > 0.0 ? 1.0 / lengthSquared : 0.0;
    }
    // Certificates (evaluateWorld): every point lies within m_pointRadius of the origin, and a
    // search looks a quarter of a mean polyline segment beyond the nearest distance, so that the
    // lead of the other segments it records can reach that far. Measured over the bundled motion
    // (instructions of the whole evaluation at n = 41): a tenth 1.368 G, a quarter 1.340 G, a
    // half 1.350 G, one 1.383 G, two 1.423 G; no certificates 1.506 G.
    m_pointRadius = 0.0;
    for (const auto* points : {&m_left, &m_rightPolyline}) {
        for (const Eigen::Vector3d& point : *points) {
            m_pointRadius = std::max(m_pointRadius, point.norm());
        }
    }
    double polylineLength = 0.0;
    for (int k = 0; k + 1 < pointCount; ++k) {
        polylineLength += (m_rightPolyline[k + 1] - m_rightPolyline[k]).norm();
    }
    m_searchMargin = pointCount > 1 ? 0.25 * polylineLength / (pointCount - 1) : 0.0;
    m_references.fill(Reference{});
    m_nextReference = 0;
    m_evaluationSerial = 0;
    m_referenceSlot.assign(samples, -1);
    m_referenceSerial.assign(samples, -1);
    m_leadOfAll.assign(samples, 0.0);
    m_leadOfRest.assign(samples, 0.0);
    m_referenceCentre.assign(samples, 0);
    m_searchCounts = {};
    m_rightWorld.resize(pointCount);
    m_chunkCentreWorld.resize(m_chunks.size());
    m_groupCentreWorld.resize(m_groups.size());
    m_nearestSegment.assign(samples, 0);
    m_distance.assign(samples, 0.0);
    m_difference.assign(samples, Eigen::Vector3d::Zero());
    m_sampleWorld.assign(samples, Eigen::Vector3d::Zero());
}

double GapEvaluator::evaluateWorld(const Eigen::Matrix3d& rotation,
                                   const Eigen::Vector3d& translation) {
    ROTAFOLD_ASSERT(!m_arcLength.empty(), "GapEvaluator used before reset()");
    // Neighbour W = Rz(2π/N)·P applied to B−; P applied to the samples of B+.
    const Eigen::Matrix3d spin = rotationAboutZ(2.0 * std::numbers::pi / m_segmentCount);
    const Eigen::Matrix3d neighbourRotation = spin * rotation;
    const Eigen::Vector3d neighbourTranslation = spin * translation;
    const int samples = sampleCount();
    double sum = 0.0;
    if (m_definition == GapDefinition::Material) {
        for (int k = 0; k < samples; ++k) {
            const Eigen::Vector3d p = affine(rotation, m_left[k], translation);
            m_sampleWorld[k] = p;
            const Eigen::Vector3d q =
                affine(neighbourRotation, m_rightAtSamples[k], neighbourTranslation);
            m_difference[k] = p - q;
            m_distance[k] = m_difference[k].norm();
            sum += m_distance[k];
        }
        return sum / samples;
    }
    for (std::size_t k = 0; k < m_rightPolyline.size(); ++k) {
        m_rightWorld[k] = affine(neighbourRotation, m_rightPolyline[k], neighbourTranslation);
    }
    for (std::size_t c = 0; c < m_chunks.size(); ++c) {
        m_chunkCentreWorld[c] = affine(neighbourRotation, m_chunks[c].centre, neighbourTranslation);
    }
    for (std::size_t g = 0; g < m_groups.size(); ++g) {
        m_groupCentreWorld[g] = affine(neighbourRotation, m_groups[g].centre, neighbourTranslation);
    }
    const int lastSegment = std::max(0, static_cast<int>(m_rightPolyline.size()) - 2);
    const bool singlePoint = m_rightPolyline.size() == 1;
    // Certificates of the nearest segment (exact, not a heuristic). Between this pose and a
    // reference pose every sample and every polyline point moves by at most δ = ‖ΔR‖₂·ρ + |Δt|
    // (ρ: their largest distance from the origin; the neighbour's ΔR and Δt are the same up to
    // the spin), so each point-to-segment distance changes by at most 2δ. For rotations
    // ‖ΔR‖₂ = ‖ΔR‖_F/√2: R − R_ref = R_ref(Q − I), Q a turn by θ, whose singular values are
    // 2 sin(θ/2) twice and 0. A sample whose other segments were all farther than its nearest
    // by more than 4δ at its reference (the pose of its last search) still has that nearest:
    // only it is measured. Failing that, one whose segments outside the three around its
    // nearest were (the nearest point may slide onto a neighbouring segment) has its nearest
    // among those three: only they are measured, in the order a search would measure them. The
    // result is the search's to the bit either way. The optimiser's iterates move by micrometres
    // near the end, so most of its evaluations search few samples.
    ++m_evaluationSerial;
    std::array<double, kReferenceCount> allowedMove{};  // 4δ per reference (+ round-off)
    const double roundOff = 1e-9 * (m_pointRadius + 1.0);
    for (int slot = 0; slot < kReferenceCount; ++slot) {
        const Reference& reference = m_references[slot];
        if (reference.serial < 0) {
            continue;
        }
        const double move =
            (rotation - reference.rotation).norm() * m_pointRadius / std::numbers::sqrt2 +
            (translation - reference.translation).norm();
        allowedMove[slot] = 4.0 * move + roundOff;
    }
    int ownSlot = -1;  // this evaluation's reference, once some sample searched
    for (int k = 0; k < samples; ++k) {
        const Eigen::Vector3d p = affine(rotation, m_left[k], translation);
        m_sampleWorld[k] = p;
        double parameter = 0.0;
        int bestSegment = 0;
        double bestParameter = 0.0;
        double best = 0.0;
        if (singlePoint) {
            best = (p - m_rightWorld[0]).squaredNorm();
        } else {
            const int warmSegment = std::min(m_nearestSegment[k], lastSegment);
            auto consider = [&](int j) ROTAFOLD_ALWAYS_INLINE_LAMBDA {
                const double d2 = segmentDistanceSquared(p, m_rightWorld[j], m_rightWorld[j + 1],
                                                         m_inverseLengthSquared[j], parameter);
                if (d2 < best) {
                    best = d2;
                    bestSegment = j;
                    bestParameter = parameter;
                }
                return d2;
            };
            const int slot = m_referenceSlot[k];
            const bool referenced = slot >= 0 && m_references[slot].serial == m_referenceSerial[k];
            const int centre = m_referenceCentre[k];  // the nearest segment at the reference
            // Every other segment still farther: the reference's nearest is the nearest.
            const bool nearestKept = referenced && m_leadOfAll[k] > allowedMove[slot];
            // Otherwise the first measured is the warm start, this sample's last nearest.
            bestSegment = nearestKept ? centre : warmSegment;
            best =
                segmentDistanceSquared(p, m_rightWorld[bestSegment], m_rightWorld[bestSegment + 1],
                                       m_inverseLengthSquared[bestSegment], bestParameter);
            if (nearestKept) {
                ++m_searchCounts.certified;
            } else if (referenced && m_leadOfRest[k] > allowedMove[slot]) {
                // The nearest is one of the three around the reference's (the warm start is one
                // of them): the others in the order a search takes.
                ++m_searchCounts.certified;
                for (int j = std::max(centre - 1, 0); j <= std::min(centre + 1, lastSegment); ++j) {
                    if (j != warmSegment) {
                        consider(j);
                    }
                }
            } else {
                ++m_searchCounts.searched;
                m_measured.clear();
                m_measured.emplace_back(warmSegment, best);
                // Skip a sphere that lies farther than the best so far plus the search margin
                // (|p − centre| ≥ radius + best distance + margin), without a square root per
                // sphere: its segments are at least that margin farther than the nearest.
                double reachBeyond = std::sqrt(best) + m_searchMargin;
                auto outOfReach = [&](const Chunk& sphere, const Eigen::Vector3d& sphereCentre) {
                    const double reach = sphere.radius + reachBeyond;
                    return (p - sphereCentre).squaredNorm() >= reach * reach;
                };
                for (std::size_t g = 0; g < m_groups.size(); ++g) {
                    if (outOfReach(m_groups[g], m_groupCentreWorld[g])) {
                        continue;
                    }
                    for (int c = m_groups[g].first; c < m_groups[g].last; ++c) {
                        if (outOfReach(m_chunks[c], m_chunkCentreWorld[c])) {
                            continue;
                        }
                        for (int j = m_chunks[c].first; j < m_chunks[c].last; ++j) {
                            if (j == warmSegment) {
                                continue;  // measured above
                            }
                            const double before = best;
                            m_measured.emplace_back(j, consider(j));
                            if (best < before) {
                                reachBeyond = std::sqrt(best) + m_searchMargin;
                            }
                        }
                    }
                }
                // The lead of the other segments, and of those outside the three around the
                // nearest: as measured, and the skipped spheres' by at least the search margin.
                double all = std::numeric_limits<double>::infinity(), rest = all;  // squared
                for (const auto& [j, d2] : m_measured) {
                    if (j != bestSegment) {
                        all = std::min(all, d2);
                        if (j < bestSegment - 1 || j > bestSegment + 1) {
                            rest = std::min(rest, d2);
                        }
                    }
                }
                const double bestDistance = std::sqrt(best);
                if (ownSlot < 0) {
                    ownSlot = m_nextReference;
                    m_nextReference = (m_nextReference + 1) % kReferenceCount;
                    m_references[ownSlot] = Reference{rotation, translation, m_evaluationSerial};
                }
                m_referenceSlot[k] = ownSlot;
                m_referenceSerial[k] = m_evaluationSerial;
                m_referenceCentre[k] = bestSegment;
                const double reached = bestDistance + m_searchMargin;
                m_leadOfAll[k] = std::min(std::sqrt(all), reached) - bestDistance;
                m_leadOfRest[k] = std::min(std::sqrt(rest), reached) - bestDistance;
            }
        }
        m_nearestSegment[k] = bestSegment;
        m_difference[k] =
            singlePoint ? Eigen::Vector3d(p - m_rightWorld[0])
                        : Eigen::Vector3d(p - ((1.0 - bestParameter) * m_rightWorld[bestSegment] +
                                               bestParameter * m_rightWorld[bestSegment + 1]));
        m_distance[k] = std::sqrt(best);
        sum += m_distance[k];
    }
    return sum / samples;
}

double GapEvaluator::evaluate(const SegmentPose& pose) {
    return evaluateWorld(pose.rotation.toRotationMatrix(), pose.translation);
}

double GapEvaluator::evaluate(const ReducedPose& pose, Jacobian* jacobian) {
    const Tilt tilt = tiltOf(pose.a, pose.b);
    const double mean = evaluateWorld(tilt.rotation, Eigen::Vector3d(pose.tx, pose.ty, 0.0));
    if (jacobian) {
        jacobianOfLast(pose, jacobian);
    }
    return mean;
}

void GapEvaluator::jacobianOfLast(const ReducedPose& pose, Jacobian* jacobian) const {
    const Tilt tilt = tiltOf(pose.a, pose.b);
    const Eigen::Matrix3d& rotation = tilt.rotation;
    const Eigen::Vector3d translation(pose.tx, pose.ty, 0.0);
    // d_k = |e_k|, e_k = A x_k + t − S(A q_k + t), A = Rx(a)·Ry(b), S = Rz(2π/N), q_k held at the
    // nearest point (its movement along the polyline is second order: the envelope theorem).
    // ∂A/∂a = [e_x]×·A and ∂A/∂b = Rx·[e_y]×·Ry = [u]×·A with u = Rx e_y = A e_y, so with
    // w = A x_k, w' = A q_k and g = e_k/d_k:
    //   ∂d/∂a = g·(e_x × w) − (Sᵀg)·(e_x × w'),   ∂d/∂b = g·(u × w) − (Sᵀg)·(u × w'),
    //   ∂d/∂t = (I − S)ᵀ g (x and y columns).
    // w and w' come from the evaluation's world points: w = p_k − t, w' = Sᵀ(p_k − e_k) − t.
    // (As matrix products, four 3×3 bilinear forms per sample were a ninth of a motion
    // evaluation.)
    const double spinCos = std::cos(2.0 * std::numbers::pi / m_segmentCount);
    const double spinSin = std::sin(2.0 * std::numbers::pi / m_segmentCount);
    const double ux = rotation(0, 1), uy = rotation(1, 1), uz = rotation(2, 1);
    // (I − S)ᵀ's first two rows: g·shift.col(0) and g·shift.col(1).
    const double shift00 = 1.0 - spinCos, shift10 = -spinSin;
    const double shift01 = spinSin, shift11 = 1.0 - spinCos;
    const int samples = sampleCount();
    jacobian->resize(samples, 4);
    for (int k = 0; k < samples; ++k) {
        const double d = m_distance[k];
        if (d <= 0.0) {
            jacobian->row(k).setZero();
            continue;
        }
        const Eigen::Vector3d& e = m_difference[k];
        const double gx = e.x() / d, gy = e.y() / d, gz = e.z() / d;
        // h = Sᵀ g
        const double hx = spinCos * gx + spinSin * gy, hy = -spinSin * gx + spinCos * gy, hz = gz;
        const Eigen::Vector3d& p = m_sampleWorld[k];
        const double wx = p.x() - translation.x(), wy = p.y() - translation.y(), wz = p.z();
        // q_world = p − e; w' = Sᵀ q_world − t
        const double qx = p.x() - e.x(), qy = p.y() - e.y(), qz = p.z() - e.z();
        const double vx = spinCos * qx + spinSin * qy - translation.x();
        const double vy = -spinSin * qx + spinCos * qy - translation.y();
        const double vz = qz;
        // a·(b × c) = det[a, b, c]
        auto triple = [](double ax, double ay, double az, double bx, double by, double bz,
                         double cx, double cy, double cz) {
            return ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
        };
        (*jacobian)(k, 0) = (gz * wy - gy * wz) - (hz * vy - hy * vz);
        (*jacobian)(k, 1) =
            triple(gx, gy, gz, ux, uy, uz, wx, wy, wz) - triple(hx, hy, hz, ux, uy, uz, vx, vy, vz);
        (*jacobian)(k, 2) = gx * shift00 + gy * shift10;
        (*jacobian)(k, 3) = gx * shift01 + gy * shift11;
    }
}

GapMetrics GapEvaluator::metrics() const {
    GapMetrics gap;
    gap.arcLength = m_arcLength;
    gap.distance = m_distance;
    double sum = 0.0, sumSquares = 0.0;
    for (const double d : m_distance) {
        sum += d;
        sumSquares += d * d;
        gap.max = std::max(gap.max, d);
    }
    const auto samples = static_cast<double>(m_distance.size());
    gap.mean = samples > 0 ? sum / samples : 0.0;
    gap.rms = samples > 0 ? std::sqrt(sumSquares / samples) : 0.0;
    return gap;
}

}  // namespace rotafold
