#include "rotafold/crease_pattern.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "rotafold/error.h"
#include "rotafold/frenet.h"

namespace rotafold {

namespace {

constexpr double kPi = std::numbers::pi;
// Steps of the high-accuracy 2D integration used only to find the crease length L.
constexpr int kRootFindingSteps = 512;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
}

Eigen::Vector2d rotate(const Eigen::Vector2d& p, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

std::string number(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

FrenetFrame flatStartFrame(double startAngle) {
    FrenetFrame state;
    const double c = std::cos(startAngle), s = std::sin(startAngle);
    state.frame << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    return state;
}

// End point of the 2D crease of length `length` whose curvature control values are spread
// evenly over [0, length]: integrateFrenet() over [0, length] in `steps` steps with κ = κ2D and
// τ = 0, bit for bit, its passes vectorised as the segment rebuild's (MATH.md §3.2): the curvature
// at every Gauss node, every step's increment, then the steps. Finding the crease length takes
// ~26 of these, on the GUI thread for every crease edit.
Eigen::Vector2d creaseEndPoint(const CreasePatternSpec& spec, double length, int steps) {
    const Pchip curvature(spec.creaseCurvature, length);
    const double h = (length - 0.0) / steps;  // as integrateFrenet() from s0 = 0
    // Per thread: patterns are made concurrently (corpora, background tasks).
    thread_local std::vector<double> nodes, kappa, tau, stepLength;
    thread_local std::vector<MagnusIncrementPair> increments;
    const auto count = static_cast<std::size_t>(steps);
    nodes.resize(2 * count);
    for (std::size_t k = 0; k < count; ++k) {
        const double s = 0.0 + static_cast<double>(k) * h;
        nodes[2 * k] = s + kMagnusNode1 * h;
        nodes[2 * k + 1] = s + kMagnusNode2 * h;
    }
    kappa.resize(2 * count);
    curvature.valuesAt(nodes.data(), nodes.size(), kappa.data());
    tau.assign(2 * count, 0.0);
    stepLength.assign(count, h);
    increments.resize((count + 1) / 2);
    magnus4Increments(stepLength.data(), kappa.data(), tau.data(), count, increments.data());
    FrenetFrame state = flatStartFrame(spec.creaseStartAngle);
    Eigen::Matrix3d frame;
    Eigen::Vector3d position;
    applyMagnusIncrements(state, increments.data(), 1, steps, &frame, &position);
    return position.head<2>();
}

// Brent's method on a bracketing interval [a, b] with f(a)·f(b) < 0.
template <class F>
double brent(F&& f, double a, double b, double fa, double fb, double tolerance) {
    double c = a, fc = fa, d = b - a, e = d;
    for (int iteration = 0; iteration < 200; ++iteration) {
        if ((fb > 0) == (fc > 0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (std::abs(fc) < std::abs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        const double tol = 2.0 * 1e-16 * std::abs(b) + 0.5 * tolerance;
        const double m = 0.5 * (c - b);
        if (std::abs(m) <= tol || fb == 0.0) {
            return b;
        }
        if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
            double p = 0.0, q = 0.0;
            const double s = fb / fa;
            if (a == c) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                const double qa = fa / fc, r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0) {
                q = -q;
            } else {
                p = -p;
            }
            if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += (std::abs(d) > tol) ? d : (m > 0 ? tol : -tol);
        fb = f(b);
    }
    return b;
}

}  // namespace

const char* loopLabelName(LoopLabel label) {
    switch (label) {
        case LoopLabel::RightBoundary:
            return "B-";
        case LoopLabel::LeftBoundary:
            return "B+";
        case LoopLabel::Edge:
            break;
    }
    return "edge";
}

void CreasePatternSpec::validate() const {
    if (segmentCount < 3 || segmentCount > 64) {
        throw InvalidInputError("the number of segments N must be between 3 and 64 (got " +
                                std::to_string(segmentCount) + ")");
    }
    if (!std::isfinite(boundaryLength) || boundaryLength <= 0.0 || boundaryLength > 1e5) {
        throw InvalidInputError(
            "the boundary crease length must be a number > 0 and <= 100000 mm (got " +
            number(boundaryLength) + ")");
    }
    if (!std::isfinite(boundaryCurvature) ||
        std::abs(boundaryCurvature) * boundaryLength > 0.5 * kPi) {
        throw InvalidInputError(
            "the boundary crease curvature k2D must be finite and turn the crease by at most "
            "90 degrees over its length, i.e. |k2D| <= " +
            number(0.5 * kPi / boundaryLength) + " /mm (got " + number(boundaryCurvature) + ")");
    }
    const double halfAngle = kPi / segmentCount;
    if (!std::isfinite(creaseStartAngle) || std::abs(creaseStartAngle) >= halfAngle) {
        throw InvalidInputError(
            "the crease start angle must lie strictly between the boundary creases, within +-" +
            number(halfAngle * 180.0 / kPi) + " degrees for N = " + std::to_string(segmentCount) +
            " (got " +
            (std::isfinite(creaseStartAngle * 180.0 / kPi)
                 ? number(creaseStartAngle * 180.0 / kPi) + " degrees"
                 : number(creaseStartAngle) + " rad") +
            ")");
    }
    if (creaseCurvature.empty() || creaseCurvature.size() > 1000) {
        throw InvalidInputError(
            "the crease needs between 1 and 1000 curvature control values (got " +
            std::to_string(creaseCurvature.size()) + ")");
    }
    for (std::size_t j = 0; j < creaseCurvature.size(); ++j) {
        if (!std::isfinite(creaseCurvature[j]) || std::abs(creaseCurvature[j]) > 1.0) {
            throw InvalidInputError("crease curvature control value " + std::to_string(j) +
                                    " must be finite with |value| <= 1 /mm (got " +
                                    number(creaseCurvature[j]) + ")");
        }
    }
}

CreasePattern::CreasePattern(CreasePatternSpec spec, int curveSegments)
    : m_spec(std::move(spec)), m_curveSegments(curveSegments) {
    m_spec.validate();
    if (curveSegments < 1 || curveSegments > 10000) {
        throw InvalidInputError("curve segments must be between 1 and 10000 (got " +
                                std::to_string(curveSegments) + ")");
    }
    buildLoop();
    findCreaseLength();
}

double CreasePattern::segmentAngle() const {
    return 2.0 * kPi / m_spec.segmentCount;
}

Eigen::Vector2d CreasePattern::boundaryPoint(double u, bool left) const {
    const double phi0 = -kPi / m_spec.segmentCount;
    const double k = m_spec.boundaryCurvature;
    Eigen::Vector2d p;
    if (std::abs(k) < 1e-15) {
        p = u * Eigen::Vector2d(std::cos(phi0), std::sin(phi0));
    } else {
        const double phi = phi0 + k * u;
        p = Eigen::Vector2d((std::sin(phi) - std::sin(phi0)) / k,
                            -(std::cos(phi) - std::cos(phi0)) / k);
    }
    return left ? rotate(p, segmentAngle()) : p;
}

void CreasePattern::buildLoop() {
    const bool curvedBoundary = std::abs(m_spec.boundaryCurvature) > 1e-15;
    const int boundaryPieces = curvedBoundary ? m_curveSegments : 1;
    const double lb = m_spec.boundaryLength;
    BoundaryLoop& loop = m_loop;
    loop = {};
    auto add = [&](const Eigen::Vector2d& p, LoopLabel outgoing) {
        loop.points.push_back(p);
        loop.edgeLabels.push_back(outgoing);
    };
    add(Eigen::Vector2d::Zero(), LoopLabel::RightBoundary);
    for (int j = 1; j < boundaryPieces; ++j) {
        add(boundaryPoint(lb * j / boundaryPieces, false), LoopLabel::RightBoundary);
    }
    const Eigen::Vector2d cMinus = boundaryPoint(lb, false);
    const Eigen::Vector2d cPlus = boundaryPoint(lb, true);
    loop.cornerMinus = static_cast<int>(loop.points.size());
    add(cMinus, LoopLabel::Edge);
    if (m_spec.rim == RimShape::Arc) {
        const double radius = cMinus.norm();
        const double angle0 = std::atan2(cMinus.y(), cMinus.x());
        for (int j = 1; j < m_curveSegments; ++j) {
            const double angle = angle0 + segmentAngle() * j / m_curveSegments;
            add(radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)), LoopLabel::Edge);
        }
    }
    loop.cornerPlus = static_cast<int>(loop.points.size());
    add(cPlus, LoopLabel::LeftBoundary);
    for (int j = boundaryPieces - 1; j >= 1; --j) {
        add(boundaryPoint(lb * j / boundaryPieces, true), LoopLabel::LeftBoundary);
    }
    const auto count = loop.points.size();
    loop.sigma.assign(count, 0.0);
    for (std::size_t k = 1; k < count; ++k) {
        loop.sigma[k] = loop.sigma[k - 1] + (loop.points[k] - loop.points[k - 1]).norm();
    }
    loop.perimeter = loop.sigma.back() + loop.points.back().norm();
    buildEdgeRuns();
}

void CreasePattern::buildEdgeRuns() {
    constexpr int kEdgesPerRun = 8;
    // Larger than the rounding of the slab test and of the edges' own tolerance (s within 1e-12
    // beyond an end), so that a skipped run can never hold the nearest hit.
    constexpr double kMargin = 1e-7;
    const auto count = static_cast<int>(m_loop.points.size());
    m_edgeVectors.resize(count);
    m_edgeLengths.resize(count);
    m_edgeRuns.clear();
    for (int k = 0; k < count; ++k) {
        m_edgeVectors[k] = m_loop.points[(k + 1) % count] - m_loop.points[k];
        m_edgeLengths[k] = m_edgeVectors[k].norm();
    }
    for (int first = 0; first < count; first += kEdgesPerRun) {
        EdgeRun run;
        run.first = first;
        run.end = std::min(first + kEdgesPerRun, count);
        run.lower = run.upper = m_loop.points[first];
        for (int k = first; k < run.end; ++k) {
            const Eigen::Vector2d& next = m_loop.points[(k + 1) % count];
            run.lower = run.lower.cwiseMin(next);
            run.upper = run.upper.cwiseMax(next);
        }
        run.lower.array() -= kMargin;
        run.upper.array() += kMargin;
        m_edgeRuns.push_back(run);
    }
}

double CreasePattern::boundaryArcLength(double sigma, bool left) const {
    return left ? m_loop.perimeter - sigma : sigma;
}

double CreasePattern::rimSignedDistance(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d& cMinus = m_loop.points[m_loop.cornerMinus];
    if (m_spec.rim == RimShape::Arc) {
        return p.norm() - cMinus.norm();
    }
    const Eigen::Vector2d edge = m_loop.points[m_loop.cornerPlus] - cMinus;
    const Eigen::Vector2d outward = Eigen::Vector2d(edge.y(), -edge.x()).normalized();
    return (p - cMinus).dot(outward);
}

void CreasePattern::findCreaseLength() {
    const double lb = m_spec.boundaryLength;
    auto excess = [&](double length) {
        return rimSignedDistance(creaseEndPoint(m_spec, length, kRootFindingSteps));
    };
    // Scan outwards for the first length that ends beyond the rim, then refine with Brent.
    constexpr int kScanSteps = 64;
    double lower = 0.0, fLower = rimSignedDistance(Eigen::Vector2d::Zero());
    double upper = 0.0, fUpper = 0.0;
    bool bracketed = false;
    for (int j = 1; j <= kScanSteps && !bracketed; ++j) {
        upper = 4.0 * lb * j / kScanSteps;
        fUpper = excess(upper);
        if (fUpper > 0.0) {
            bracketed = true;
        } else {
            lower = upper;
            fLower = fUpper;
        }
    }
    if (!bracketed) {
        throw GeometryError(
            "the central crease does not reach the rim within 4 times the boundary length; "
            "reduce its curvature or change its start angle");
    }
    m_creaseLength = brent(excess, lower, upper, fLower, fUpper, 1e-12);
    m_creaseCurvature = Pchip(m_spec.creaseCurvature, m_creaseLength);
    m_creaseEnd = creaseEndPoint(m_spec, m_creaseLength, kRootFindingSteps);

    // The crease must stay inside the segment: check a dense polyline of it.
    constexpr int kChecks = 256;
    const FrenetFrame start = flatStartFrame(m_spec.creaseStartAngle);
    FrenetFrame state = start;
    const double h = m_creaseLength / kChecks;
    auto curvature = [&](double s, double& kappa, double& tau) {
        kappa = m_creaseCurvature.value(s);
        tau = 0.0;
    };
    for (int j = 0; j < kChecks - 1; ++j) {
        magnus4Step(state, j * h, h, curvature);
        if (!contains(state.position.head<2>())) {
            throw GeometryError(
                "the central crease leaves the segment through a boundary crease "
                "at s = " +
                number((j + 1) * h) +
                " mm before it reaches the rim; reduce its curvature or change "
                "its start angle");
        }
    }
    // σ of the crease end on the rim: the nearest rim edge.
    double best = std::numeric_limits<double>::infinity();
    const auto count = m_loop.points.size();
    for (std::size_t k = 0; k < count; ++k) {
        if (m_loop.edgeLabels[k] != LoopLabel::Edge) {
            continue;
        }
        const Eigen::Vector2d a = m_loop.points[k];
        const Eigen::Vector2d e = m_loop.points[(k + 1) % count] - a;
        const double t = std::clamp((m_creaseEnd - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
        const double distance = (a + t * e - m_creaseEnd).norm();
        if (distance < best) {
            best = distance;
            m_creaseEndSigma = m_loop.sigma[k] + t * e.norm();
        }
    }
}

std::optional<RayHit> CreasePattern::castRay(const Eigen::Vector2d& origin,
                                             const Eigen::Vector2d& direction,
                                             double minDistance) const {
    double best = std::numeric_limits<double>::infinity();
    int bestEdge = -1;
    double bestAlong = 0.0;
    const bool oneRun = m_edgeRuns.size() == 1;  // a straight-sided outline: no box to test
    // 1/d per axis once per ray: four divisions per box were most of the box tests' time.
    const bool parallel[2] = {std::abs(direction.x()) < 1e-300, std::abs(direction.y()) < 1e-300};
    double inverse[2] = {0.0, 0.0};
    for (int axis = 0; axis < 2 && !oneRun; ++axis) {
        inverse[axis] = parallel[axis] ? 0.0 : 1.0 / direction[axis];
    }
    for (const EdgeRun& run : m_edgeRuns) {
        // Slab test: the ray's parameter interval inside the run's box, against (minDistance,
        // best). Edges of a run the ray misses or reaches only beyond the best hit cannot win.
        double enter = -std::numeric_limits<double>::infinity();
        double leave = std::numeric_limits<double>::infinity();
        bool misses = false;
        for (int axis = 0; axis < 2 && !misses && !oneRun; ++axis) {
            const double o = origin[axis];
            if (parallel[axis]) {
                misses = o < run.lower[axis] || o > run.upper[axis];
                continue;
            }
            double t0 = (run.lower[axis] - o) * inverse[axis];
            double t1 = (run.upper[axis] - o) * inverse[axis];
            if (t0 > t1) {
                std::swap(t0, t1);
            }
            enter = std::max(enter, t0);
            leave = std::min(leave, t1);
        }
        if (!oneRun && (misses || enter > leave || leave <= minDistance || enter > best)) {
            continue;
        }
        for (int k = run.first; k < run.end; ++k) {
            const Eigen::Vector2d& e = m_edgeVectors[k];
            double det = cross2(direction, e);
            if (std::abs(det) < 1e-15) {
                continue;  // parallel to this edge
            }
            const Eigen::Vector2d w = m_loop.points[k] - origin;
            // The hit is at t = tNumerator/det along the ray and s = sNumerator/det along the edge.
            // With det made positive the tests compare numerators with multiples of det, and only
            // a new nearest hit pays for the division (a division per edge was most of the time).
            double tNumerator = cross2(w, e);
            double sNumerator = cross2(w, direction);
            if (det < 0.0) {
                det = -det;
                tNumerator = -tNumerator;
                sNumerator = -sNumerator;
            }
            if (tNumerator <= minDistance * det || sNumerator < -1e-12 * det ||
                sNumerator > (1.0 + 1e-12) * det || !(tNumerator < best * det)) {
                continue;
            }
            const double inverseDet = 1.0 / det;
            best = tNumerator * inverseDet;
            bestEdge = k;
            bestAlong = std::clamp(sNumerator * inverseDet, 0.0, 1.0);
        }
    }
    if (bestEdge < 0) {
        return std::nullopt;
    }
    return RayHit{best, m_loop.edgeLabels[bestEdge],
                  m_loop.sigma[bestEdge] + bestAlong * m_edgeLengths[bestEdge], bestEdge};
}

bool CreasePattern::contains(const Eigen::Vector2d& point) const {
    // Crossings of the ray from the point towards +x, counted edge by edge (their order does not
    // matter). A run whose box lies above, below or left of the point holds no crossing: its
    // edges' ends are all on one side of the point's y (the box is wider than the ends by
    // kMargin) or their crossings left of it (the crossing is computed within a few ulps of the
    // edge, far inside the margin), so skipping it changes no answer. The crease check of a
    // pattern asks 255 times, and a curved outline has ~200 edges.
    bool inside = false;
    const auto count = m_loop.points.size();
    for (const EdgeRun& run : m_edgeRuns) {
        if (point.y() < run.lower.y() || point.y() > run.upper.y() || point.x() > run.upper.x()) {
            continue;
        }
        for (int edge = run.first; edge < run.end; ++edge) {
            const Eigen::Vector2d& a = m_loop.points[(edge + 1) % count];
            const Eigen::Vector2d& b = m_loop.points[edge];
            if ((a.y() > point.y()) != (b.y() > point.y())) {
                const double x = a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
                if (point.x() < x) {
                    inside = !inside;
                }
            }
        }
    }
    return inside;
}

LoopLabel CreasePattern::nearestOutlinePart(const Eigen::Vector2d& point) const {
    double best = std::numeric_limits<double>::infinity();
    LoopLabel label = LoopLabel::Edge;
    const auto count = m_loop.points.size();
    // The first nearest edge, as a scan of every edge finds it; a run of edges whose box is no
    // nearer than the nearest edge so far cannot hold a nearer one (its box holds its edges,
    // widened by more than their rounding), so it is skipped (segmentEdges asks for every edge
    // of the outline: ~200 loop edges each on a curved outline).
    for (const EdgeRun& run : m_edgeRuns) {
        const Eigen::Vector2d outside =
            (run.lower - point).cwiseMax(point - run.upper).cwiseMax(0.0);
        if (outside.squaredNorm() >= best) {
            continue;
        }
        for (auto k = static_cast<std::size_t>(run.first); k < static_cast<std::size_t>(run.end);
             ++k) {
            const Eigen::Vector2d& a = m_loop.points[k];
            const Eigen::Vector2d e = m_loop.points[(k + 1) % count] - a;
            const double t = std::clamp((point - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
            const double distance = (a + t * e - point).squaredNorm();
            if (distance < best) {
                best = distance;
                label = m_loop.edgeLabels[k];
            }
        }
    }
    return label;
}

void CreasePattern::cornersBetween(double sigmaFrom, double sigmaTo,
                                   std::vector<int>& corners) const {
    corners.clear();
    constexpr double kEps = 1e-9;
    const auto& sigma = m_loop.sigma;
    auto first = std::upper_bound(sigma.begin() + 1, sigma.end(), sigmaFrom + kEps);
    for (auto it = first; it != sigma.end() && *it < sigmaTo - kEps; ++it) {
        corners.push_back(static_cast<int>(it - sigma.begin()));
    }
}

Eigen::Vector2d CreasePattern::areaCentroid() const {
    double area = 0.0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    const auto count = m_loop.points.size();
    for (std::size_t k = 0; k < count; ++k) {
        const Eigen::Vector2d& a = m_loop.points[k];
        const Eigen::Vector2d& b = m_loop.points[(k + 1) % count];
        const double w = cross2(a, b);
        area += w;
        centroid += w * (a + b);
    }
    return centroid / (3.0 * area);
}

FlatCrease sampleFlatCrease(const CreasePattern& pattern, int samples, int substeps) {
    ROTAFOLD_ASSERT(samples >= 2 && substeps >= 1, "crease sampling too small");
    FlatCrease crease;
    const double length = pattern.creaseLength();
    const Pchip& curvature = pattern.creaseCurvature();
    const double h = length / (samples - 1);
    FrenetFrame state = flatStartFrame(pattern.spec().creaseStartAngle);
    auto curvatureTorsion = [&](double s, double& kappa, double& tau) {
        kappa = curvature.value(s);
        tau = 0.0;
    };
    crease.arcLength.resize(samples);
    crease.position.resize(samples);
    crease.tangent.resize(samples);
    crease.normal.resize(samples);
    crease.curvature.resize(samples);
    for (int i = 0; i < samples; ++i) {
        if (i > 0) {
            state = integrateFrenet(state, (i - 1) * h, i * h, substeps, curvatureTorsion);
        }
        const double s = (i == samples - 1) ? length : i * h;
        crease.arcLength[i] = s;
        crease.position[i] = state.position.head<2>();
        crease.tangent[i] = state.frame.col(0).head<2>().normalized();
        crease.normal[i] = Eigen::Vector2d(-crease.tangent[i].y(), crease.tangent[i].x());
        crease.curvature[i] = curvature.value(s);
    }
    crease.endSnapDistance = (crease.position.back() - pattern.creaseEnd()).norm();
    crease.position.back() = pattern.creaseEnd();
    return crease;
}

}  // namespace rotafold
