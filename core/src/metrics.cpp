#include "rotafold/metrics.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace rotafold {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
}

double wrapAngle(double angle) {
    return std::remainder(angle, 2.0 * std::numbers::pi);
}

// Intersection parameters of segments p + t·r and q + u·s; false when parallel.
bool intersect(const Eigen::Vector2d& p, const Eigen::Vector2d& r, const Eigen::Vector2d& q,
               const Eigen::Vector2d& s, double& t, double& u) {
    const double det = cross2(r, s);
    if (std::abs(det) < 1e-15) {
        return false;
    }
    const Eigen::Vector2d w = q - p;
    t = cross2(w, s) / det;
    u = cross2(w, r) / det;
    return true;
}

}  // namespace

bool SegmentMetrics::valid() const {
    return crossings.empty() && focal.violations == 0 && tangentRulings == 0 && !foldInfeasible;
}

double maxFlatness(const SegmentShape& shape) {
    double worst = 0.0;
    for (const Face& face : shape.faces) {
        const auto v = shape.vertices(face);
        if (v.size() < 4) {
            continue;
        }
        if (v.size() == 4) {
            // Vertex-to-plane distance of each vertex from the plane of the other three (flat_vp).
            for (int k = 0; k < 4; ++k) {
                const Eigen::Vector3d& a = shape.vertices3d[v[(k + 1) % 4]];
                const Eigen::Vector3d& b = shape.vertices3d[v[(k + 2) % 4]];
                const Eigen::Vector3d& c = shape.vertices3d[v[(k + 3) % 4]];
                const Eigen::Vector3d normal = (b - a).cross(c - a);
                const double norm = normal.norm();
                if (norm < 1e-14) {
                    continue;
                }
                worst = std::max(worst, std::abs((shape.vertices3d[v[k]] - a).dot(normal)) / norm);
            }
            continue;
        }
        // More corners: distance to the least-squares plane.
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int index : v) {
            centroid += shape.vertices3d[index];
        }
        centroid /= static_cast<double>(v.size());
        Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
        for (int index : v) {
            const Eigen::Vector3d d = shape.vertices3d[index] - centroid;
            covariance += d * d.transpose();
        }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
        const Eigen::Vector3d normal = solver.eigenvectors().col(0);
        for (int index : v) {
            worst = std::max(worst, std::abs((shape.vertices3d[index] - centroid).dot(normal)));
        }
    }
    return worst;
}

double maxAngleSumError(const SegmentShape& shape) {
    const int n = shape.creaseSampleCount;
    std::vector<double> sum(n, 0.0);
    for (const Face& face : shape.faces) {
        const auto v = shape.vertices(face);
        const auto count = v.size();
        for (std::size_t k = 0; k < count; ++k) {
            if (v[k] >= n) {
                continue;
            }
            const Eigen::Vector3d& x = shape.vertices3d[v[k]];
            const Eigen::Vector3d a = shape.vertices3d[v[(k + count - 1) % count]] - x;
            const Eigen::Vector3d b = shape.vertices3d[v[(k + 1) % count]] - x;
            sum[v[k]] += std::atan2(a.cross(b).norm(), a.dot(b));
        }
    }
    double worst = 0.0;
    for (int i = 1; i + 1 < n; ++i) {
        if (shape.rulingsLeft[i].length > 0.0 && shape.rulingsRight[i].length > 0.0) {
            worst = std::max(worst, std::abs(sum[i] - 2.0 * std::numbers::pi));
        }
    }
    return worst * kDegrees;
}

double maxIsometryError(const SegmentShape& shape) {
    double worst = 0.0;
    for (const Face& face : shape.faces) {
        const auto v = shape.vertices(face);
        for (std::size_t a = 0; a < v.size(); ++a) {
            for (std::size_t b = a + 1; b < v.size(); ++b) {
                const double flat = (shape.vertices2d[v[a]] - shape.vertices2d[v[b]]).norm();
                const double folded = (shape.vertices3d[v[a]] - shape.vertices3d[v[b]]).norm();
                worst = std::max(worst, std::abs(folded - flat));
            }
        }
    }
    return worst;
}

double maxFoldError(const SegmentShape& shape) {
    const int n = shape.creaseSampleCount;
    std::vector<const Face*> leftFace(n, nullptr), rightFace(n, nullptr);
    for (const Face& face : shape.faces) {
        if (face.kind == FaceKind::Ruling) {
            (face.side == Side::Left ? leftFace : rightFace)[face.interval] = &face;
        }
    }
    double worst = 0.0;
    for (int i = 0; i + 1 < n; ++i) {
        if (!leftFace[i] || !rightFace[i]) {
            continue;
        }
        // Signed dihedral atan2((n_R × n_L)·ê, n_L·n_R), §1.6.
        const Eigen::Vector3d nL = faceNormal(shape, *leftFace[i]);
        const Eigen::Vector3d nR = faceNormal(shape, *rightFace[i]);
        const Eigen::Vector3d edge = (shape.vertices3d[i + 1] - shape.vertices3d[i]).normalized();
        const double fold = std::atan2(nR.cross(nL).dot(edge), nL.dot(nR));
        worst = std::max(worst, std::abs(wrapAngle(fold - shape.foldAngleMidpoint[i])));
    }
    return worst * kDegrees;
}

namespace {

// Boxes over runs of 2D segments: a segment pair can only cross where their boxes overlap, so a
// whole run is skipped when the query's box misses it (pure pruning: the answer is the one of
// the exhaustive test).
using Box2 = Eigen::AlignedBox2d;

constexpr int kPruneRun = 16;  // segments per bounding box

// Which side of the line through a ruling a point lies on, for pruning before the exact test:
// a segment whose two ends lie on the same side of the line, farther than `margin`, cannot meet
// the ruling. The exact test's parameter along that segment is f₀/(f₀ − f₁) of these same signed
// values, so with both beyond a margin a million times their rounding error it falls outside
// [0, 1] as computed too: the pruned pairs are exactly pairs the exact test refuses.
struct RulingLine {
    Eigen::Vector2d origin;
    Eigen::Vector2d normal;  // the ruling vector turned by 90°: |normal| = ℓ
    double margin = 0.0;

    double side(const Eigen::Vector2d& x) const { return normal.dot(x - origin); }
    bool strictlyOneSide(double f0, double f1) const {
        return (f0 > margin && f1 > margin) || (f0 < -margin && f1 < -margin);
    }
    // The whole box on one side: its centre's value ± the box's reach along the normal.
    bool boxOnOneSide(const Box2& box) const {
        const Eigen::Vector2d half = 0.5 * box.sizes();
        const double reach = std::abs(normal.x()) * half.x() + std::abs(normal.y()) * half.y();
        const double centre = side(box.center());
        return centre - reach > margin || centre + reach < -margin;
    }
};

}  // namespace

std::vector<RulingCrossing> findRulingCrossings(const SegmentShape& shape) {
    constexpr double kEps = 1e-9;
    std::vector<RulingCrossing> crossings;
    const int n = shape.creaseSampleCount;
    // The pattern's extent sets the side test's margin (1e-9 of it, in mm from the line): the
    // rounding of a side value is ~1e-16 of extent × ℓ.
    double extent = 1.0;
    for (const Eigen::Vector2d& v : shape.vertices2d) {
        extent = std::max({extent, std::abs(v.x()), std::abs(v.y())});
    }
    constexpr double kMarginPerExtent = 1e-9;
    // Boxes over runs of crease edges.
    std::vector<Box2> creaseRuns;
    for (int first = 0; first + 1 < n; first += kPruneRun) {
        Box2 box;
        for (int k = first; k <= std::min(first + kPruneRun, n - 1); ++k) {
            box.extend(shape.vertices2d[k]);
        }
        creaseRuns.push_back(box);
    }
    std::vector<Box2> rulingBoxes(n);
    std::vector<Box2> rulingRuns;
    std::vector<Eigen::Vector2d> ends(n);
    std::vector<double> creaseSide(n);
    for (Side side : {Side::Left, Side::Right}) {
        const auto& rulings = shape.rulings(side);
        rulingRuns.assign((n + kPruneRun - 1) / kPruneRun, Box2{});
        for (int i = 0; i < n; ++i) {
            rulingBoxes[i] = Box2{};
            ends[i] = shape.vertices2d[i] + rulings[i].length * rulings[i].direction2d;
            if (rulings[i].length > 0.0) {
                rulingBoxes[i].extend(shape.vertices2d[i]);
                rulingBoxes[i].extend(ends[i]);
                rulingRuns[i / kPruneRun].extend(rulingBoxes[i]);
            }
        }
        for (int i = 0; i < n; ++i) {
            const Ruling& first = rulings[i];
            if (first.length <= 0.0) {
                continue;
            }
            const Eigen::Vector2d& p = shape.vertices2d[i];
            const Eigen::Vector2d r = first.length * first.direction2d;
            const RulingLine line{p, Eigen::Vector2d(-r.y(), r.x()),
                                  kMarginPerExtent * extent * first.length};
            // Against every later ruling of the same side.
            for (int run = i / kPruneRun; run < static_cast<int>(rulingRuns.size()); ++run) {
                if (!rulingRuns[run].intersects(rulingBoxes[i]) ||
                    line.boxOnOneSide(rulingRuns[run])) {
                    continue;
                }
                for (int j = std::max(i + 1, run * kPruneRun);
                     j < std::min(n, (run + 1) * kPruneRun); ++j) {
                    const Ruling& second = rulings[j];
                    if (second.length <= 0.0 ||
                        line.strictlyOneSide(line.side(shape.vertices2d[j]), line.side(ends[j]))) {
                        continue;
                    }
                    const Eigen::Vector2d& q = shape.vertices2d[j];
                    const Eigen::Vector2d s = second.length * second.direction2d;
                    double t = 0.0, u = 0.0;
                    if (intersect(p, r, q, s, t, u) && t > kEps && t < 1.0 - kEps && u > kEps &&
                        u < 1.0 - kEps) {
                        crossings.push_back({side, i, j, false, p + t * r});
                    }
                }
            }
            // Against every crease edge not adjacent to the ruling's crease vertex.
            for (int run = 0; run < static_cast<int>(creaseRuns.size()); ++run) {
                if (!creaseRuns[run].intersects(rulingBoxes[i]) ||
                    line.boxOnOneSide(creaseRuns[run])) {
                    continue;
                }
                const int firstEdge = run * kPruneRun;
                const int lastEdge = std::min((run + 1) * kPruneRun, n - 1);  // exclusive
                for (int k = firstEdge; k <= lastEdge; ++k) {
                    creaseSide[k] = line.side(shape.vertices2d[k]);
                }
                for (int k = firstEdge; k < lastEdge; ++k) {
                    if (k == i - 1 || k == i ||
                        line.strictlyOneSide(creaseSide[k], creaseSide[k + 1])) {
                        continue;
                    }
                    const Eigen::Vector2d& q = shape.vertices2d[k];
                    const Eigen::Vector2d s = shape.vertices2d[k + 1] - q;
                    double t = 0.0, u = 0.0;
                    if (intersect(p, r, q, s, t, u) && t > kEps && t <= 1.0 && u >= 0.0 &&
                        u <= 1.0) {
                        crossings.push_back({side, i, k, true, p + t * r});
                    }
                }
            }
        }
    }
    return crossings;
}

FocalCheck checkFocalDistances(const SegmentShape& shape) {
    FocalCheck check;
    const int n = shape.creaseSampleCount;
    if (n < 3) {
        return check;
    }
    for (Side side : {Side::Left, Side::Right}) {
        const auto& rulings = shape.rulings(side);
        for (int i = 0; i < n; ++i) {
            const Ruling& ruling = rulings[i];
            if (ruling.length <= 0.0) {
                continue;
            }
            const int lo = std::max(i - 1, 0), hi = std::min(i + 1, n - 1);
            const double rate = (rulings[hi].angle() - rulings[lo].angle()) /
                                (shape.arcLength[hi] - shape.arcLength[lo]);
            const double k2d = shape.curvature2d[i];
            // left: v* = sin β / (κ2D + β'),  right: v* = sin β / (β' − κ2D)   (§2.5)
            const double denominator = side == Side::Left ? k2d + rate : rate - k2d;
            if (denominator == 0.0) {
                continue;
            }
            const double focal = ruling.sinAngle / denominator;
            if (focal <= 0.0) {
                continue;
            }
            if (focal < ruling.length) {
                ++check.violations;
            }
            check.margin = std::min(check.margin, (focal - ruling.length) / ruling.length);
        }
    }
    return check;
}

SegmentMetrics measureRulings(const SegmentShape& shape) {
    SegmentMetrics metrics;
    metrics.crossings = findRulingCrossings(shape);
    metrics.focal = checkFocalDistances(shape);
    metrics.tangentRulings = shape.tangentRulingCount();
    metrics.foldInfeasible = shape.foldInfeasible;
    return metrics;
}

SegmentMetrics measureSegment(const SegmentShape& shape) {
    SegmentMetrics metrics = measureRulings(shape);
    metrics.flatnessMax = maxFlatness(shape);
    metrics.angleSumErrorMax = maxAngleSumError(shape);
    metrics.isometryMax = maxIsometryError(shape);
    metrics.foldErrorMax = maxFoldError(shape);
    return metrics;
}

}  // namespace rotafold
