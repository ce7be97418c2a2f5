#include "rotafold/collision.h"

#include "plane_geometry.h"

#include <Eigen/Geometry>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <tuple>

#include "rotafold/error.h"
#include "rotafold/parallel.h"

namespace rotafold {

namespace {

using Triangle3 = Eigen::Vector3d[3];
using Triangle2 = std::array<Eigen::Vector2d, 3>;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
}

double segmentSegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
    const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
    const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
        return 0.0;  // proper crossing
    }
    return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d),
                     pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)});
}

bool pointInTriangle(const Eigen::Vector2d& p, const Triangle2& t) {
    const double s0 = cross2(t[1] - t[0], p - t[0]);
    const double s1 = cross2(t[2] - t[1], p - t[1]);
    const double s2 = cross2(t[0] - t[2], p - t[2]);
    return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

template <class Indices>
bool sharesVertex(const Indices& a, const Indices& b) {
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (a[i] == b[j]) {
                return true;
            }
        }
    }
    return false;
}

bool touches(const Triangle2& a, const Triangle2& b, double tolerance) {
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (segmentSegmentDistance(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]) <= tolerance) {
                return true;
            }
        }
    }
    return pointInTriangle(a[0], b) || pointInTriangle(b[0], a);
}

// 2D overlap of the interiors of two coplanar triangles, by separating axes.
bool coplanarInteriorsOverlap(const Triangle3& a, const Triangle3& b, const Eigen::Vector3d& normal,
                              double epsilon) {
    int drop = 0;
    normal.cwiseAbs().maxCoeff(&drop);
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    Triangle2 a2, b2;
    for (int k = 0; k < 3; ++k) {
        a2[k] = Eigen::Vector2d(a[k][u], a[k][v]);
        b2[k] = Eigen::Vector2d(b[k][u], b[k][v]);
    }
    for (const Triangle2* t : {&a2, &b2}) {
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector2d edge = (*t)[(k + 1) % 3] - (*t)[k];
            const Eigen::Vector2d axis(-edge.y(), edge.x());
            double minA = std::numeric_limits<double>::infinity(), maxA = -minA;
            double minB = minA, maxB = -minA;
            for (int m = 0; m < 3; ++m) {
                minA = std::min(minA, axis.dot(a2[m]));
                maxA = std::max(maxA, axis.dot(a2[m]));
                minB = std::min(minB, axis.dot(b2[m]));
                maxB = std::max(maxB, axis.dot(b2[m]));
            }
            if (std::min(maxA, maxB) - std::max(minA, minB) <= epsilon * axis.norm()) {
                return false;
            }
        }
    }
    return true;
}

// The stretch of the line p0 + t·D where triangle `t` crosses the plane with signed vertex
// distances `distance`: the crossing points' parameters.
void crossingInterval(const Triangle3& t, const double (&distance)[3], double epsilon,
                      const Eigen::Vector3d& direction, double& low, double& high,
                      Eigen::Vector3d& lowPoint) {
    low = std::numeric_limits<double>::infinity();
    high = -low;
    auto add = [&](const Eigen::Vector3d& p) {
        const double s = p.dot(direction);
        if (s < low) {
            low = s;
            lowPoint = p;
        }
        high = std::max(high, s);
    };
    for (int k = 0; k < 3; ++k) {
        const int next = (k + 1) % 3;
        if (std::abs(distance[k]) <= epsilon) {
            add(t[k]);
        }
        if ((distance[k] > epsilon && distance[next] < -epsilon) ||
            (distance[k] < -epsilon && distance[next] > epsilon)) {
            const double s = distance[k] / (distance[k] - distance[next]);
            add(t[k] + s * (t[next] - t[k]));
        }
    }
}

// A bounding volume: the interval of the points along the three axes and along the six
// diagonals x ± y, y ± z, z ± x (an 18-sided discrete oriented polytope). The triangles of a
// ruling face are slivers as long as the ruling and as wide as a crease interval; their
// axis-aligned boxes are mostly empty space (at n = 161 the box of a triangle of the dome met
// those of a quarter of the others, of which one in ten came near it). The diagonals cut the
// boxes of slanted slivers down to about their width.
struct Box {
    static constexpr int kAxes = 9;
    double lower[kAxes], upper[kAxes];

    // Uninitialised: the arrays of boxes are written whole (filling them first was a fiftieth of
    // a motion evaluation); empty() is the box that extend() starts from.
    static Box empty() {
        Box box;
        std::fill(std::begin(box.lower), std::end(box.lower),
                  std::numeric_limits<double>::infinity());
        std::fill(std::begin(box.upper), std::end(box.upper),
                  -std::numeric_limits<double>::infinity());
        return box;
    }
    void extend(const Eigen::Vector3d& p) {
        const double along[kAxes] = {p.x(),         p.y(),         p.z(),
                                     p.x() + p.y(), p.x() - p.y(), p.y() + p.z(),
                                     p.y() - p.z(), p.z() + p.x(), p.z() - p.x()};
        for (int axis = 0; axis < kAxes; ++axis) {
            lower[axis] = std::min(lower[axis], along[axis]);
            upper[axis] = std::max(upper[axis], along[axis]);
        }
    }
    void extend(const Box& other) {
        for (int axis = 0; axis < kAxes; ++axis) {
            lower[axis] = std::min(lower[axis], other.lower[axis]);
            upper[axis] = std::max(upper[axis], other.upper[axis]);
        }
    }
    // Widened by `margin` in every coordinate (a diagonal by twice that).
    void widen(double margin) {
        for (int axis = 0; axis < kAxes; ++axis) {
            const double by = axis < 3 ? margin : 2.0 * margin;
            lower[axis] -= by;
            upper[axis] += by;
        }
    }
    // Only the diagonals widened: their sums are rounded, the coordinates are not.
    void padDiagonals(double margin) {
        for (int axis = 3; axis < kAxes; ++axis) {
            lower[axis] -= margin;
            upper[axis] += margin;
        }
    }
    double centre(int axis) const { return 0.5 * (lower[axis] + upper[axis]); }
    bool overlaps(const Box& other) const {
#ifdef __SSE2__
        // Two axes per comparison and no branch per axis: most tested pairs are apart along one
        // axis or another, and which one is unpredictable (as branches, the tests were 40 % of
        // the check's instructions). "Not ≤" so that a NaN is apart, as it was.
        __m128d apart = _mm_setzero_pd();
        for (int axis = 0; axis + 1 < kAxes; axis += 2) {
            apart = _mm_or_pd(
                apart, _mm_cmpnle_pd(_mm_loadu_pd(lower + axis), _mm_loadu_pd(other.upper + axis)));
            apart = _mm_or_pd(
                apart, _mm_cmpnle_pd(_mm_loadu_pd(other.lower + axis), _mm_loadu_pd(upper + axis)));
        }
        return _mm_movemask_pd(apart) == 0 && lower[kAxes - 1] <= other.upper[kAxes - 1] &&
               other.lower[kAxes - 1] <= upper[kAxes - 1];
#else
        bool overlap = true;
        for (int axis = 0; axis < kAxes; ++axis) {
            overlap =
                overlap && lower[axis] <= other.upper[axis] && other.lower[axis] <= upper[axis];
        }
        return overlap;
#endif
    }
};

// A bounding-volume hierarchy (axis-aligned boxes, median split) over boxes. Its topology
// is built once; the boxes of a turned copy of the triangles are refitted into the same
// topology (the copy's triangles are the same ones, moved), and the two hierarchies are
// traversed together. One query per triangle against the tree instead was two thirds of a
// motion evaluation at n = 161: every query descended from the root on its own.
class BoxTree {
public:
    // The node boxes and the leaves' boxes, in the tree's order, of one set of boxes.
    struct Boxes {
        std::vector<Box> nodes;
        std::vector<Box> leaves;  // leaves[k] is the box m_order[k]
    };

    explicit BoxTree(const std::vector<Box>& boxes) {
        m_order.resize(boxes.size());
        for (std::size_t k = 0; k < boxes.size(); ++k) {
            m_order[k] = static_cast<int>(k);
        }
        if (!boxes.empty()) {
            build(boxes, 0, static_cast<int>(boxes.size()));
        }
    }

    // `boxes` (as many as the tree was built on, moved) fitted into this tree's topology.
    void fit(const std::vector<Box>& boxes, Boxes& fitted) const {
        fitted.leaves.resize(m_order.size());
        for (std::size_t k = 0; k < m_order.size(); ++k) {
            fitted.leaves[k] = boxes[m_order[k]];
        }
        fitted.nodes.resize(m_nodes.size());
        // Children come after their parent (pre-order): fit from the back.
        for (int index = static_cast<int>(m_nodes.size()) - 1; index >= 0; --index) {
            const Node& node = m_nodes[index];
            Box& box = fitted.nodes[index];
            if (node.left < 0) {
                box = fitted.leaves[node.first];
                for (int k = node.first + 1; k < node.last; ++k) {
                    box.extend(fitted.leaves[k]);
                }
            } else {
                box = fitted.nodes[node.left];
                box.extend(fitted.nodes[node.right]);
            }
        }
    }

    // Calls visit(s, t) for every triangle s of `first` and t of `second` whose boxes overlap,
    // once. With `self` (`second` is `first`, perhaps widened) only for s ≠ t, each unordered
    // pair once, in either order. `stop()` true ends the traversal.
    template <typename Visit, typename Stop>
    void forEachOverlap(const Boxes& first, const Boxes& second, bool self, Visit&& visit,
                        Stop&& stop) const {
        if (m_nodes.empty()) {
            return;
        }
        thread_local std::vector<std::pair<int, int>> stack;
        stack.clear();
        stack.emplace_back(0, 0);
        while (!stack.empty() && !stop()) {
            const auto [a, b] = stack.back();
            stack.pop_back();
            const bool same = self && a == b;
            if (!same && !first.nodes[a].overlaps(second.nodes[b])) {
                continue;
            }
            const Node& nodeA = m_nodes[a];
            const Node& nodeB = m_nodes[b];
            if (nodeA.left < 0 && nodeB.left < 0) {
                for (int i = nodeA.first; i < nodeA.last; ++i) {
                    const Box& box = first.leaves[i];
                    for (int j = same ? i + 1 : nodeB.first; j < nodeB.last; ++j) {
                        if (box.overlaps(second.leaves[j])) {
                            visit(m_order[i], m_order[j]);
                        }
                    }
                }
            } else if (same) {
                stack.emplace_back(nodeA.left, nodeA.left);
                stack.emplace_back(nodeA.left, nodeA.right);
                stack.emplace_back(nodeA.right, nodeA.right);
            } else if (nodeB.left < 0) {
                stack.emplace_back(nodeA.left, b);
                stack.emplace_back(nodeA.right, b);
            } else if (nodeA.left < 0) {
                stack.emplace_back(a, nodeB.left);
                stack.emplace_back(a, nodeB.right);
            } else {
                stack.emplace_back(nodeA.left, nodeB.left);
                stack.emplace_back(nodeA.left, nodeB.right);
                stack.emplace_back(nodeA.right, nodeB.left);
                stack.emplace_back(nodeA.right, nodeB.right);
            }
        }
    }

private:
    struct Node {
        int left = -1, right = -1;  // children, or -1 for a leaf
        int first = 0, last = 0;    // the leaf's range of m_order
    };
    static constexpr int kLeafSize = 8;

    int build(const std::vector<Box>& boxes, int first, int last) {
        const int index = static_cast<int>(m_nodes.size());
        m_nodes.emplace_back();
        if (last - first <= kLeafSize) {
            m_nodes[index].first = first;
            m_nodes[index].last = last;
            return index;
        }
        Box centres = Box::empty();
        for (int k = first; k < last; ++k) {
            const Box& box = boxes[m_order[k]];
            centres.extend(Eigen::Vector3d(box.centre(0), box.centre(1), box.centre(2)));
        }
        int axis = 0;
        for (int other = 1; other < 3; ++other) {
            if (centres.upper[other] - centres.lower[other] >
                centres.upper[axis] - centres.lower[axis]) {
                axis = other;
            }
        }
        // The depth stays logarithmic for any count: the split is the median.
        const int middle = (first + last) / 2;
        std::nth_element(
            m_order.begin() + first, m_order.begin() + middle, m_order.begin() + last,
            [&](int a, int b) { return boxes[a].centre(axis) < boxes[b].centre(axis); });
        const int left = build(boxes, first, middle);
        const int right = build(boxes, middle, last);
        m_nodes[index].left = left;
        m_nodes[index].right = right;
        return index;
    }

    std::vector<int> m_order;
    std::vector<Node> m_nodes;
};

}  // namespace

bool flatTrianglesTouch(const std::array<Eigen::Vector2d, 3>& first,
                        const std::array<Eigen::Vector2d, 3>& second, double tolerance) {
    return touches(first, second, tolerance);
}

void CollisionOptions::validate() const {
    if (!(contactTolerance >= 0.0) || !std::isfinite(contactTolerance) ||
        !(touchTolerance >= 0.0) || !std::isfinite(touchTolerance)) {
        throw InvalidInputError("collision tolerances must be finite and not negative");
    }
}

namespace {

// What the pair test needs of one triangle alone. findCollisions() meets each triangle in many
// pairs; computing its normal and edge lengths once instead of once per pair (two square roots
// and a normalisation each) made the collision benchmark 1.3 to 1.9 times as fast (dome at
// n = 41: 412 → 220 µs), with the same result bit for bit: these are the values the pair test
// computed itself.
struct PreparedTriangle {
    Eigen::Vector3d vertex[3];
    Eigen::Vector3d unitNormal;
    double normalLength = 0.0;
    double edgeScale = 0.0;  // the longer of the two edges from vertex 0
};

void prepare(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             PreparedTriangle& prepared) {
    prepared.vertex[0] = a;
    prepared.vertex[1] = b;
    prepared.vertex[2] = c;
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    prepared.normalLength = normal.norm();
    prepared.unitNormal = normal.normalized();
    prepared.edgeScale = std::max((b - a).norm(), (c - a).norm());
}

// preparedTrianglesIntersect()'s coplanarity tolerance for a pair with these edge scales.
double intersectionTolerance(double firstEdgeScale, double secondEdgeScale) {
    const double scale = std::max(firstEdgeScale, secondEdgeScale);
    return 1e-12 * std::max(scale, 1.0);
}

// At least that tolerance for `fixed` against a turned copy of `turned`, whose edge scale is
// `turned`'s up to rounding.
double toleranceBound(const PreparedTriangle& fixed, const PreparedTriangle& turned) {
    return intersectionTolerance(fixed.edgeScale, turned.edgeScale * (1.0 + 1e-9));
}

// The other triangle's vertices all farther than `epsilon` on one side of the plane of `plane`,
// with the distances computed as preparedTrianglesIntersect() computes them.
bool onOneSideOfPlane(const PreparedTriangle& plane, const Eigen::Vector3d (&other)[3],
                      double epsilon) {
    double d[3];
    for (int k = 0; k < 3; ++k) {
        d[k] = plane.unitNormal.dot(other[k] - plane.vertex[0]);
    }
    return (d[0] > epsilon && d[1] > epsilon && d[2] > epsilon) ||
           (d[0] < -epsilon && d[1] < -epsilon && d[2] < -epsilon);
}

bool preparedTrianglesIntersect(const PreparedTriangle& firstTriangle,
                                const PreparedTriangle& secondTriangle, double* depth,
                                Eigen::Vector3d* point, bool* coplanarOut) {
    if (coplanarOut) {
        *coplanarOut = false;
    }
    const Triangle3& first = firstTriangle.vertex;
    const Triangle3& second = secondTriangle.vertex;
    // Möller's interval test: each triangle must straddle the other's plane, and the two
    // stretches where they cross the common line must overlap.
    const double scale = std::max(firstTriangle.edgeScale, secondTriangle.edgeScale);
    const double epsilon = intersectionTolerance(firstTriangle.edgeScale, secondTriangle.edgeScale);
    if (firstTriangle.normalLength <= epsilon * scale ||
        secondTriangle.normalLength <= epsilon * scale) {
        return false;  // a degenerate (zero-area) triangle pierces nothing
    }
    const Eigen::Vector3d& unitFirst = firstTriangle.unitNormal;
    const Eigen::Vector3d& unitSecond = secondTriangle.unitNormal;
    auto oneSide = [&](const double(&d)[3]) {
        return (d[0] > epsilon && d[1] > epsilon && d[2] > epsilon) ||
               (d[0] < -epsilon && d[1] < -epsilon && d[2] < -epsilon);
    };
    double toSecond[3], toFirst[3];  // first's vertices to second's plane, and vice versa
    for (int k = 0; k < 3; ++k) {
        toSecond[k] = unitSecond.dot(first[k] - second[0]);
    }
    if (oneSide(toSecond)) {
        return false;  // the usual outcome: decided before the other three distances
    }
    for (int k = 0; k < 3; ++k) {
        toFirst[k] = unitFirst.dot(second[k] - first[0]);
    }
    if (oneSide(toFirst)) {
        return false;
    }
    const bool coplanar = std::abs(toSecond[0]) <= epsilon && std::abs(toSecond[1]) <= epsilon &&
                          std::abs(toSecond[2]) <= epsilon;
    if (coplanar) {
        if (!coplanarInteriorsOverlap(first, second, unitFirst, epsilon)) {
            return false;
        }
        if (depth) {
            *depth = 0.0;
        }
        if (point) {
            *point = (first[0] + first[1] + first[2]) / 3.0;
        }
        if (coplanarOut) {
            *coplanarOut = true;
        }
        return true;
    }
    const Eigen::Vector3d direction = unitFirst.cross(unitSecond).normalized();
    double lowFirst = 0, highFirst = 0, lowSecond = 0, highSecond = 0;
    Eigen::Vector3d lowPointFirst, lowPointSecond;
    crossingInterval(first, toSecond, epsilon, direction, lowFirst, highFirst, lowPointFirst);
    crossingInterval(second, toFirst, epsilon, direction, lowSecond, highSecond, lowPointSecond);
    const double low = std::max(lowFirst, lowSecond), high = std::min(highFirst, highSecond);
    if (!(high - low > epsilon)) {
        return false;  // disjoint, or touching in a point
    }
    // How far each triangle reaches through the other's plane on its shorter side; the pair's
    // penetration is the smaller of the two (pushing that triangle back separates them).
    auto protrusion = [](const double(&d)[3]) {
        double above = 0.0, below = 0.0;
        for (const double v : d) {
            above = std::max(above, v);
            below = std::max(below, -v);
        }
        return std::min(above, below);
    };
    const double penetration = std::min(protrusion(toSecond), protrusion(toFirst));
    if (penetration <= epsilon) {
        return false;  // one lies on one side of the other's plane: they touch (a fold)
    }
    if (depth) {
        *depth = penetration;
    }
    if (point) {
        const Eigen::Vector3d& base = lowFirst >= lowSecond ? lowPointFirst : lowPointSecond;
        *point = base + 0.5 * (high - low) * direction;
    }
    return true;
}

}  // namespace

bool trianglesIntersect(const Eigen::Vector3d (&first)[3], const Eigen::Vector3d (&second)[3],
                        double* depth, Eigen::Vector3d* point, bool* coplanarOut) {
    PreparedTriangle a, b;
    prepare(first[0], first[1], first[2], a);
    prepare(second[0], second[1], second[2], b);
    return preparedTrianglesIntersect(a, b, depth, point, coplanarOut);
}

namespace {

// The boxes of the triangles of `points`, widened by `margin` in every coordinate and their
// diagonals by `diagonalPadding` as well. Each point's nine projections once, not once per
// triangle it is a corner of.
void triangleBoxes(const std::vector<Eigen::Vector3d>& points,
                   const std::vector<Eigen::Vector3i>& triangles, double margin,
                   double diagonalPadding, std::vector<Box>& boxes) {
    thread_local std::vector<std::array<double, Box::kAxes>> along;
    along.resize(points.size());
    for (std::size_t v = 0; v < points.size(); ++v) {
        const Eigen::Vector3d& p = points[v];
        along[v] = {p.x(),         p.y(),         p.z(),         p.x() + p.y(), p.x() - p.y(),
                    p.y() + p.z(), p.y() - p.z(), p.z() + p.x(), p.z() - p.x()};
    }
    boxes.resize(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const auto& a = along[triangles[t][0]];
        const auto& b = along[triangles[t][1]];
        const auto& c = along[triangles[t][2]];
        Box& box = boxes[t];
        for (int axis = 0; axis < Box::kAxes; ++axis) {
            const double by = axis < 3 ? margin : 2.0 * margin + diagonalPadding;
            box.lower[axis] = std::min({a[axis], b[axis], c[axis]}) - by;
            box.upper[axis] = std::max({a[axis], b[axis], c[axis]}) + by;
        }
    }
}

// The tree over the triangles of `shape`, kept for the next shapes with the same triangles (the
// frames of a motion, the steps of a drag). It is built on the flat sheet: a group of triangles
// close in the sheet stays as small in space (the folding is an isometry). Any tree finds the
// same pairs, so the tree only decides the speed; the frames of a motion move the sheet's
// vertices (their rulings turn) by a few millimetres, which leaves the tree as good as new, and
// the tree is built again only when a vertex has moved by more than a twentieth of the sheet's
// size (another design with the same faces, or a ruling that now ends on another crease).
// Built for each shape, the tree was a twenty-fifth of a motion evaluation at n = 161.
const BoxTree& treeFor(const SegmentShape& shape, const Triangulation& triangulation) {
    // Keyed by the faces of the triangles, not by the triangles: a quad whose shorter diagonal
    // changes between frames has its two triangles in the same place of the sheet.
    struct Cached {
        std::vector<int> faceOfTriangle;
        std::vector<Eigen::Vector2d> flatVertices;  // the sheet the tree was built on
        std::optional<BoxTree> tree;
    };
    thread_local Cached cached;
    auto movedFar = [&] {
        if (cached.flatVertices.size() != shape.vertices2d.size()) {
            return true;
        }
        double extent = 0.0, moved = 0.0;
        for (std::size_t v = 0; v < shape.vertices2d.size(); ++v) {
            extent = std::max(extent, shape.vertices2d[v].cwiseAbs().maxCoeff());
            moved = std::max(moved,
                             (shape.vertices2d[v] - cached.flatVertices[v]).cwiseAbs().maxCoeff());
        }
        return moved > 0.05 * extent;
    };
    if (!cached.tree || cached.faceOfTriangle != triangulation.faceOfTriangle || movedFar()) {
        std::vector<Eigen::Vector3d> flat(shape.vertices2d.size());
        for (std::size_t v = 0; v < flat.size(); ++v) {
            flat[v] << shape.vertices2d[v], 0.0;
        }
        std::vector<Box> boxes;
        triangleBoxes(flat, triangulation.triangles, 0.0, 0.0, boxes);
        cached.tree.emplace(boxes);
        cached.faceOfTriangle = triangulation.faceOfTriangle;
        cached.flatVertices = shape.vertices2d;
    }
    return *cached.tree;
}

// The working memory of a check, per thread and reused by the next check: at n = 161 the boxes
// alone are a few hundred kB, which the allocator returned to the system after each check and
// mapped afresh for the next (the page faults were half of a check's time).
struct CheckScratch {
    std::vector<Eigen::Vector3d> world;
    std::vector<Box> boxes;
    BoxTree::Boxes fixedBoxes;
    std::vector<PreparedTriangle> fixedTriangles;
};
struct CopyScratch {
    std::vector<Eigen::Vector3d> moved;
    std::vector<Box> movedBoxes;
    BoxTree::Boxes movedFitted;
    std::vector<PreparedTriangle> movedTriangles;
    std::vector<char> movedPrepared;
};

// findCollisions(); with `stopAtFirst` it stops at the first colliding pair (collides()).
CollisionReport detectCollisions(const SegmentShape& shape, const SegmentPose& pose,
                                 int segmentCount, const CollisionOptions& options, int threads,
                                 bool stopAtFirst) {
    options.validate();
    if (segmentCount < 1) {
        throw InvalidInputError("collision check: the model needs at least one segment");
    }
    CollisionReport report;
    const Triangulation triangulation = triangulate(shape);
    const auto& triangles = triangulation.triangles;
    const int triangleCount = static_cast<int>(triangles.size());
    if (triangleCount == 0) {
        return report;
    }
    thread_local CheckScratch scratch;
    std::vector<Eigen::Vector3d>& world = scratch.world;
    world.resize(shape.vertices3d.size());
    for (std::size_t k = 0; k < world.size(); ++k) {
        world[k] = pose.apply(shape.vertices3d[k]);
    }
    // The diagonals' padding: their round-off, and the pairs the exact test could still call
    // touching (within its tolerance of 1e-12 of the size), many times over. Along the axes the
    // boxes are what they were before the diagonals, so that no pair is tested that was not.
    double extent = 1.0;
    for (const Eigen::Vector3d& point : world) {
        extent = std::max(extent, point.cwiseAbs().maxCoeff());
    }
    const double diagonalPadding = 1e-6 * extent;
    // The boxes' margin along the axes, half on either triangle. A reported pair intersects (the
    // exact test's tolerance is 1e-12 of the size): its boxes meet within rounding, and the
    // contact tolerance only sorts the intersecting pairs afterwards. (Widened by the whole
    // tolerance, 0.1 mm of paper, the boxes met 5 % more pairs for nothing.)
    const double boxMargin = 0.5 * std::min(options.contactTolerance, 1e-6 * extent);
    std::vector<Box>& boxes = scratch.boxes;
    triangleBoxes(world, triangles, boxMargin, diagonalPadding, boxes);
    const BoxTree& tree = treeFor(shape, triangulation);
    BoxTree::Boxes& fixedBoxes = scratch.fixedBoxes;
    tree.fit(boxes, fixedBoxes);
    std::vector<PreparedTriangle>& fixedTriangles = scratch.fixedTriangles;
    fixedTriangles.resize(triangleCount);
    for (int t = 0; t < triangleCount; ++t) {
        prepare(world[triangles[t][0]], world[triangles[t][1]], world[triangles[t][2]],
                fixedTriangles[t]);
    }

    // (faceA, copy, faceB) → the deepest collision of that face pair. The copies are
    // independent: each fills a map of its own (on `threads` threads), merged after.
    struct Deepest {
        FaceCollision collision;
        int movedTriangle = 0, fixedTriangle = 0;  // the tie-break between equally deep pairs
    };
    using FacePairs = std::map<std::tuple<int, int, int>, Deepest>;
    const int lastCopy = segmentCount / 2;
    std::vector<FacePairs> perCopy(static_cast<std::size_t>(lastCopy) + 1);
    std::vector<int> testsPerCopy(static_cast<std::size_t>(lastCopy) + 1, 0);
    std::atomic<bool> found{false};  // a collision found, with stopAtFirst
    parallelFor(lastCopy + 1, threads, nullptr, [&](int copy, int) {
        FacePairs& byFacePair = perCopy[static_cast<std::size_t>(copy)];
        int& triangleTests = testsPerCopy[static_cast<std::size_t>(copy)];
        const double angle = 2.0 * std::numbers::pi * copy / segmentCount;
        const Eigen::Matrix3d spin = rotationAboutZ(angle);
        const Eigen::Matrix2d spin2 = spin.topLeftCorner<2, 2>();
        const bool halfTurn = copy > 0 && 2 * copy == segmentCount;
        // The copy's vertices and the triangles' boxes, refitted into the tree. Copy 0 is the
        // segment itself, traversed against itself: the pairs whose boxes meet, each once.
        thread_local CopyScratch copyScratch;
        std::vector<Eigen::Vector3d>& moved = copyScratch.moved;
        BoxTree::Boxes& movedFitted = copyScratch.movedFitted;
        if (copy > 0) {
            moved.resize(world.size());
            for (std::size_t k = 0; k < world.size(); ++k) {
                moved[k] = spin * world[k];
            }
            std::vector<Box>& movedBoxes = copyScratch.movedBoxes;
            triangleBoxes(moved, triangles, boxMargin, diagonalPadding, movedBoxes);
            tree.fit(movedBoxes, movedFitted);
        }
        const std::vector<Eigen::Vector3d>& movedWorld = copy > 0 ? moved : world;
        // Prepared only for a triangle that meets some box; copy 0's are the fixed ones.
        std::vector<PreparedTriangle>& movedTriangles = copyScratch.movedTriangles;
        std::vector<char>& movedPrepared = copyScratch.movedPrepared;
        if (copy > 0) {
            movedTriangles.resize(triangleCount);
            movedPrepared.assign(triangleCount, 0);
        }
        auto stop = [&] { return stopAtFirst && found.load(std::memory_order_relaxed); };
        tree.forEachOverlap(
            fixedBoxes, copy > 0 ? movedFitted : fixedBoxes, copy == 0,
            [&](int s, int t) {
                if (stop()) {
                    return;
                }
                if (copy == 0 && s > t) {
                    std::swap(s, t);  // each unordered pair once, as (lower, higher)
                }
                // At the half turn (s, t) and (t, s) are rotations of each other.
                if (halfTurn && s > t) {
                    return;
                }
                // Within the segment, triangles sharing a vertex touch in the flat sheet: a fold,
                // never a collision (the flat test below would say so after the dearer one).
                if (copy == 0 && sharesVertex(triangles[s], triangles[t])) {
                    return;
                }
                ++triangleTests;
                // The test's usual verdict first, without preparing the moved triangle: all its
                // vertices beyond one side of s's plane. The tolerance here is at least the test's
                // own (the moved triangle's edges are t's, turned), so every pair refused here the
                // test refuses too.
                const Eigen::Vector3d movedVertices[3] = {movedWorld[triangles[t][0]],
                                                          movedWorld[triangles[t][1]],
                                                          movedWorld[triangles[t][2]]};
                if (onOneSideOfPlane(fixedTriangles[s], movedVertices,
                                     toleranceBound(fixedTriangles[s], fixedTriangles[t]))) {
                    return;
                }
                if (copy > 0 && !movedPrepared[t]) {
                    prepare(movedVertices[0], movedVertices[1], movedVertices[2],
                            movedTriangles[t]);
                    movedPrepared[t] = 1;
                }
                const PreparedTriangle& movedTriangle =
                    copy > 0 ? movedTriangles[t] : fixedTriangles[t];
                double depth = 0.0;
                Eigen::Vector3d point;
                bool coplanar = false;
                if (!preparedTrianglesIntersect(fixedTriangles[s], movedTriangle, &depth, &point,
                                                &coplanar) ||
                    (!coplanar && depth < options.contactTolerance)) {
                    return;
                }
                // Only now (it is the rarer case and the dearer test): neighbours in the sheet meet
                // at a fold, which is no collision.
                Triangle2 flatA, flatB;
                for (int k = 0; k < 3; ++k) {
                    flatA[k] = shape.vertices2d[triangles[s][k]];
                    flatB[k] = spin2 * shape.vertices2d[triangles[t][k]];
                }
                if (touches(flatA, flatB, options.touchTolerance)) {
                    return;
                }
                const int faceA = triangulation.faceOfTriangle[s];
                const int faceB = triangulation.faceOfTriangle[t];
                const auto key = std::make_tuple(faceA, copy, faceB);
                auto [it, inserted] = byFacePair.try_emplace(key);
                // The deepest pair; between equally deep ones (coplanar layers) the first in the
                // order of (moved triangle, fixed triangle), whatever order the traversal takes.
                const Deepest& kept = it->second;
                const bool earlier =
                    t < kept.movedTriangle || (t == kept.movedTriangle && s < kept.fixedTriangle);
                if (inserted || depth > kept.collision.depth ||
                    (depth == kept.collision.depth && earlier)) {
                    it->second = Deepest{FaceCollision{faceA, copy, faceB, depth, point}, t, s};
                }
                if (stopAtFirst) {
                    found = true;
                }
            },
            stop);
    });
    FacePairs byFacePair;
    for (int copy = 0; copy <= lastCopy; ++copy) {
        byFacePair.merge(perCopy[static_cast<std::size_t>(copy)]);  // disjoint: the copy is a key
        report.triangleTests += testsPerCopy[static_cast<std::size_t>(copy)];
    }
    for (const auto& [key, deepest] : byFacePair) {
        const FaceCollision& collision = deepest.collision;
        report.collisions.push_back(collision);
        report.maxDepth = std::max(report.maxDepth, collision.depth);
        report.collidingFaces.push_back(collision.faceA);
        report.collidingFaces.push_back(collision.faceB);
        // Copies of this pair in the whole model (see the header: the symmetry classes).
        const bool halfTurn = collision.copy > 0 && 2 * collision.copy == segmentCount;
        if (halfTurn) {
            report.modelPairCount +=
                (collision.faceA == collision.faceB ? 1 : 2) * (segmentCount / 2);
        } else {
            report.modelPairCount += segmentCount;
        }
    }
    std::sort(report.collidingFaces.begin(), report.collidingFaces.end());
    report.collidingFaces.erase(
        std::unique(report.collidingFaces.begin(), report.collidingFaces.end()),
        report.collidingFaces.end());
    return report;
}

}  // namespace

CollisionReport findCollisions(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
                               const CollisionOptions& options, int threads) {
    return detectCollisions(shape, pose, segmentCount, options, threads, false);
}

bool collides(const SegmentShape& shape, const SegmentPose& pose, int segmentCount,
              const CollisionOptions& options, int threads) {
    return !detectCollisions(shape, pose, segmentCount, options, threads, true).empty();
}

}  // namespace rotafold
