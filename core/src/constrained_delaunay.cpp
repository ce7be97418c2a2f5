#include "rotafold/constrained_delaunay.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_set>

#include "rotafold/error.h"

namespace rotafold {

namespace {

// A triangle: vertices counter-clockwise; neighbour[i] lies across the edge opposite vertex[i]
// (from vertex[i + 1] to vertex[i + 2]), −1 where there is none.
struct Triangle {
    std::array<int, 3> vertex{};
    std::array<int, 3> neighbour{-1, -1, -1};
};

int next(int i) {
    return i == 2 ? 0 : i + 1;
}
int previous(int i) {
    return i == 0 ? 2 : i - 1;
}

// Where triangle `other` keeps `triangle` among its neighbours.
int neighbourIndex(const Triangle& other, int triangle) {
    int j = 0;
    while (other.neighbour[j] != triangle) {
        ++j;
    }
    return j;
}

std::uint64_t edgeKey(int a, int b) {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b));
    const auto hi = static_cast<std::uint64_t>(std::max(a, b));
    return (hi << 32) | lo;
}

class Triangulator {
public:
    explicit Triangulator(const std::vector<Eigen::Vector2d>& points) : m_points(points) {
        Eigen::AlignedBox2d box;
        for (const Eigen::Vector2d& p : points) {
            if (!p.allFinite()) {
                throw InvalidInputError("a point to triangulate is not finite");
            }
            box.extend(p);
        }
        m_extent = std::max(box.sizes().maxCoeff(), 1e-300);
        // A triangle far around the points, removed at the end: every point falls inside it.
        const Eigen::Vector2d centre = box.center();
        const double s = 50.0 * m_extent;
        m_super = static_cast<int>(m_points.size());
        m_points.push_back(centre + Eigen::Vector2d(-s, -s));
        m_points.push_back(centre + Eigen::Vector2d(s, -s));
        m_points.push_back(centre + Eigen::Vector2d(0.0, s));
        m_triangles.push_back({{m_super, m_super + 1, m_super + 2}, {-1, -1, -1}});
        m_vertexTriangle.assign(m_points.size(), -1);
        for (int k = 0; k < 3; ++k) {
            m_vertexTriangle[m_super + k] = 0;
        }
    }

    void insertAll() {
        for (int p = 0; p < m_super; ++p) {
            insert(p);
        }
    }

    void recover(const std::vector<std::array<int, 2>>& constraints) {
        for (const auto& c : constraints) {
            m_constrained.insert(edgeKey(c[0], c[1]));
        }
        for (const auto& c : constraints) {
            recoverOne(c[0], c[1]);
        }
    }

    std::vector<Eigen::Vector3i> result() const {
        std::vector<Eigen::Vector3i> out;
        out.reserve(m_triangles.size());
        for (const Triangle& t : m_triangles) {
            if (t.vertex[0] < m_super && t.vertex[1] < m_super && t.vertex[2] < m_super) {
                out.emplace_back(t.vertex[0], t.vertex[1], t.vertex[2]);
            }
        }
        return out;
    }

private:
    double orient(int a, int b, int c) const {
        const Eigen::Vector2d u = m_points[b] - m_points[a];
        const Eigen::Vector2d v = m_points[c] - m_points[a];
        return u.x() * v.y() - u.y() * v.x();
    }
    double orient(int a, int b, const Eigen::Vector2d& p) const {
        const Eigen::Vector2d u = m_points[b] - m_points[a];
        const Eigen::Vector2d v = p - m_points[a];
        return u.x() * v.y() - u.y() * v.x();
    }
    // > 0 when d lies inside the circle through the counter-clockwise a, b, c.
    double inCircle(int a, int b, int c, int d) const {
        const Eigen::Vector2d pa = m_points[a] - m_points[d];
        const Eigen::Vector2d pb = m_points[b] - m_points[d];
        const Eigen::Vector2d pc = m_points[c] - m_points[d];
        return pa.squaredNorm() * (pb.x() * pc.y() - pc.x() * pb.y()) +
               pb.squaredNorm() * (pc.x() * pa.y() - pa.x() * pc.y()) +
               pc.squaredNorm() * (pa.x() * pb.y() - pb.x() * pa.y());
    }

    // The triangle containing p, by a visibility walk from the last triangle made.
    int locate(const Eigen::Vector2d& p) const {
        int t = m_lastTriangle;
        const std::size_t limit = 4 * m_triangles.size() + 16;
        for (std::size_t step = 0; step < limit; ++step) {
            const Triangle& tri = m_triangles[t];
            int across = -1;
            // Start at a different edge each step so that the walk cannot cycle.
            for (int k = 0; k < 3; ++k) {
                const int i = static_cast<int>((step + k) % 3);
                if (orient(tri.vertex[next(i)], tri.vertex[previous(i)], p) < 0.0) {
                    across = i;
                    break;
                }
            }
            if (across < 0 || tri.neighbour[across] < 0) {
                return t;
            }
            t = tri.neighbour[across];
        }
        // Round-off made the walk wander: the triangle that contains p best.
        int best = 0;
        double bestMargin = -1e300;
        for (std::size_t k = 0; k < m_triangles.size(); ++k) {
            const Triangle& tri = m_triangles[k];
            double margin = 1e300;
            for (int i = 0; i < 3; ++i) {
                margin = std::min(margin, orient(tri.vertex[next(i)], tri.vertex[previous(i)], p));
            }
            if (margin > bestMargin) {
                bestMargin = margin;
                best = static_cast<int>(k);
            }
        }
        return best;
    }

    void setNeighbourLink(int triangle, int from, int to) {
        if (triangle < 0) {
            return;
        }
        for (int& n : m_triangles[triangle].neighbour) {
            if (n == from) {
                n = to;
                return;
            }
        }
    }

    void insert(int p) {
        const Eigen::Vector2d& point = m_points[p];
        const int t = locate(point);
        const Triangle tri = m_triangles[t];
        for (int v : tri.vertex) {
            if ((m_points[v] - point).norm() <= 1e-9 * m_extent) {
                throw InvalidInputError("two points to triangulate coincide (points " +
                                        std::to_string(std::min(v, p)) + " and " +
                                        std::to_string(std::max(v, p)) + ")");
            }
        }
        // On an edge (to round-off): split the two triangles that share it.
        for (int i = 0; i < 3; ++i) {
            const int a = tri.vertex[next(i)], b = tri.vertex[previous(i)];
            const double length = (m_points[b] - m_points[a]).norm();
            if (std::abs(orient(a, b, point)) <= 1e-10 * length * length && tri.neighbour[i] >= 0) {
                splitEdge(t, i, p);
                return;
            }
        }
        const int a = tri.vertex[0], b = tri.vertex[1], c = tri.vertex[2];
        const int na = tri.neighbour[0], nb = tri.neighbour[1], nc = tri.neighbour[2];
        const int t0 = t;
        const int t1 = static_cast<int>(m_triangles.size());
        const int t2 = t1 + 1;
        m_triangles[t0] = {{a, b, p}, {t1, t2, nc}};
        m_triangles.push_back({{b, c, p}, {t2, t0, na}});
        m_triangles.push_back({{c, a, p}, {t0, t1, nb}});
        setNeighbourLink(na, t, t1);
        setNeighbourLink(nb, t, t2);
        m_vertexTriangle[a] = t0;
        m_vertexTriangle[b] = t1;
        m_vertexTriangle[c] = t2;
        m_vertexTriangle[p] = t0;
        m_lastTriangle = t0;
        legalize(t0, 2);
        legalize(t1, 2);
        legalize(t2, 2);
    }

    // p on the edge opposite vertex i of triangle t.
    void splitEdge(int t, int i, int p) {
        const Triangle tri = m_triangles[t];
        const int c = tri.vertex[i], a = tri.vertex[next(i)], b = tri.vertex[previous(i)];
        const int u = tri.neighbour[i];
        const int nA = tri.neighbour[next(i)], nB = tri.neighbour[previous(i)];
        const Triangle other = m_triangles[u];
        const int j = neighbourIndex(other, t);
        const int d = other.vertex[j];
        const int uB = other.neighbour[next(j)], uA = other.neighbour[previous(j)];
        const int a1 = t, b1 = u;
        const int a2 = static_cast<int>(m_triangles.size());
        const int b2 = a2 + 1;
        m_triangles[a1] = {{c, a, p}, {b2, a2, nB}};
        m_triangles[b1] = {{d, b, p}, {a2, b2, uA}};
        m_triangles.push_back({{b, c, p}, {a1, b1, nA}});
        m_triangles.push_back({{a, d, p}, {b1, a1, uB}});
        setNeighbourLink(nA, t, a2);
        setNeighbourLink(uB, u, b2);
        m_vertexTriangle[c] = a1;
        m_vertexTriangle[a] = a1;
        m_vertexTriangle[b] = b1;
        m_vertexTriangle[d] = b1;
        m_vertexTriangle[p] = a1;
        m_lastTriangle = a1;
        for (int k : {a1, a2, b1, b2}) {
            legalize(k, 2);
        }
    }

    // Flips the edge opposite vertex e of triangle t; afterwards t and the returned triangle
    // hold that vertex at index 0 and the new edge runs from it to the far vertex.
    int flip(int t, int e) {
        const Triangle tri = m_triangles[t];
        const int p = tri.vertex[e], a = tri.vertex[next(e)], b = tri.vertex[previous(e)];
        const int u = tri.neighbour[e];
        const int tA = tri.neighbour[next(e)], tB = tri.neighbour[previous(e)];
        const Triangle other = m_triangles[u];
        const int j = neighbourIndex(other, t);
        const int d = other.vertex[j];
        const int uB = other.neighbour[next(j)], uA = other.neighbour[previous(j)];
        m_triangles[t] = {{p, a, d}, {uB, u, tB}};
        m_triangles[u] = {{p, d, b}, {uA, tA, t}};
        setNeighbourLink(uB, u, t);
        setNeighbourLink(tA, t, u);
        m_vertexTriangle[p] = t;
        m_vertexTriangle[a] = t;
        m_vertexTriangle[d] = t;
        m_vertexTriangle[b] = u;
        return u;
    }

    bool isConstrained(int a, int b) const { return m_constrained.count(edgeKey(a, b)) != 0; }

    // Lawson: restores the Delaunay property across the edge opposite vertex e of triangle t and
    // onwards, the new point being that vertex.
    void legalize(int t, int e) {
        std::vector<std::pair<int, int>> stack{{t, e}};
        while (!stack.empty()) {
            const auto [tri, edge] = stack.back();
            stack.pop_back();
            const Triangle& current = m_triangles[tri];
            const int u = current.neighbour[edge];
            if (u < 0 ||
                isConstrained(current.vertex[next(edge)], current.vertex[previous(edge)])) {
                continue;
            }
            const Triangle& other = m_triangles[u];
            const int j = neighbourIndex(other, tri);
            if (inCircle(current.vertex[0], current.vertex[1], current.vertex[2],
                         other.vertex[j]) <= 0.0) {
                continue;
            }
            const int second = flip(tri, edge);
            stack.emplace_back(tri, 0);
            stack.emplace_back(second, 0);
        }
    }

    // A triangle with edge a→b or b→a and the index of the vertex opposite it, or {−1, −1}.
    std::pair<int, int> findEdge(int a, int b) const {
        const auto opposite = [&](int t) {
            const Triangle& tri = m_triangles[t];
            for (int i = 0; i < 3; ++i) {
                const int x = tri.vertex[next(i)], y = tri.vertex[previous(i)];
                if ((x == a && y == b) || (x == b && y == a)) {
                    return i;
                }
            }
            return -1;
        };
        // Around a: across the edge from a to the vertex after it, then on.
        int t = m_vertexTriangle[a];
        for (std::size_t step = 0; t >= 0 && step < m_triangles.size(); ++step) {
            const int i = opposite(t);
            if (i >= 0) {
                return {t, i};
            }
            const Triangle& tri = m_triangles[t];
            int k = 0;
            while (tri.vertex[k] != a) {
                ++k;
            }
            t = tri.neighbour[next(k)];
            if (t == m_vertexTriangle[a]) {
                break;
            }
        }
        return {-1, -1};
    }

    [[noreturn]] void throwThrough(int a, int b, int w) const {
        throw GeometryError("the constraint from point " + std::to_string(a) + " to point " +
                            std::to_string(b) + " passes through point " + std::to_string(w) +
                            " or crosses another constraint");
    }

    // Sloan 1993, §3: the edges crossing a→b, flipped away one by one.
    void recoverOne(int a, int b) {
        if (a == b) {
            throw InvalidInputError("a constraint joins point " + std::to_string(a) + " to itself");
        }
        if (findEdge(a, b).first >= 0) {
            return;
        }
        std::deque<std::array<int, 2>> crossing;
        // The triangle at a that the segment leaves through.
        int t = m_vertexTriangle[a];
        int x = -1, y = -1;
        for (std::size_t step = 0; step <= m_triangles.size(); ++step) {
            const Triangle& tri = m_triangles[t];
            int k = 0;
            while (tri.vertex[k] != a) {
                ++k;
            }
            const int vx = tri.vertex[next(k)], vy = tri.vertex[previous(k)];
            const double ox = orient(a, b, vx), oy = orient(a, b, vy);
            if (ox < 0.0 && oy > 0.0) {
                x = vx;
                y = vy;
                t = tri.neighbour[k];
                break;
            }
            if ((ox == 0.0 && orient(a, vx, b) == 0.0 &&
                 (m_points[vx] - m_points[a]).dot(m_points[b] - m_points[a]) > 0.0)) {
                throwThrough(a, b, vx);
            }
            t = tri.neighbour[next(k)];
            if (t < 0) {
                break;
            }
        }
        if (x < 0 || isConstrained(x, y)) {
            throwThrough(a, b, x < 0 ? a : x);
        }
        crossing.push_back({x, y});
        for (std::size_t step = 0; step <= m_triangles.size(); ++step) {
            if (t < 0) {
                throwThrough(a, b, x);
            }
            const Triangle& tri = m_triangles[t];
            int w = -1;
            for (int v : tri.vertex) {
                if (v != x && v != y) {
                    w = v;
                }
            }
            if (w == b) {
                break;
            }
            const double ow = orient(a, b, w);
            if (ow == 0.0 || isConstrained(x, y)) {
                throwThrough(a, b, w);
            }
            int across = 0;
            if (ow > 0.0) {
                y = w;  // leaves through x–w
            } else {
                x = w;  // leaves through w–y
            }
            if (isConstrained(x, y)) {
                throwThrough(a, b, w);
            }
            crossing.push_back({x, y});
            // The triangle across the new crossed edge.
            for (int i = 0; i < 3; ++i) {
                const int p = tri.vertex[next(i)], q = tri.vertex[previous(i)];
                if ((p == x && q == y) || (p == y && q == x)) {
                    across = i;
                }
            }
            t = tri.neighbour[across];
        }
        std::vector<std::array<int, 2>> created;
        std::size_t sinceFlip = 0;
        while (!crossing.empty()) {
            const auto edge = crossing.front();
            crossing.pop_front();
            const auto [tri, e] = findEdge(edge[0], edge[1]);
            if (tri < 0) {
                throwThrough(a, b, edge[0]);
            }
            const Triangle& current = m_triangles[tri];
            const int p = current.vertex[e];
            const int u = current.neighbour[e];
            const Triangle& other = m_triangles[u];
            const int j = neighbourIndex(other, tri);
            const int d = other.vertex[j];
            // The quadrilateral must be strictly convex for its diagonal to turn.
            const bool convex = orient(p, d, edge[0]) * orient(p, d, edge[1]) < 0.0;
            if (!convex) {
                crossing.push_back(edge);
                if (++sinceFlip > 4 * crossing.size() + 8) {
                    throwThrough(a, b, edge[0]);
                }
                continue;
            }
            sinceFlip = 0;
            flip(tri, e);
            const bool stillCrossing =
                p != a && p != b && d != a && d != b && orient(a, b, p) * orient(a, b, d) < 0.0;
            if (stillCrossing) {
                crossing.push_back({p, d});
            } else {
                created.push_back({p, d});
            }
        }
        m_constrained.insert(edgeKey(a, b));
        // Sloan §3, step 4: the new edges made Delaunay again (the constraint stays).
        for (bool changed = true; changed;) {
            changed = false;
            for (auto& edge : created) {
                if (edge[0] < 0 || isConstrained(edge[0], edge[1])) {
                    continue;
                }
                const auto [tri, e] = findEdge(edge[0], edge[1]);
                if (tri < 0) {
                    continue;
                }
                const Triangle& current = m_triangles[tri];
                const int u = current.neighbour[e];
                if (u < 0) {
                    continue;
                }
                const Triangle& other = m_triangles[u];
                const int j = neighbourIndex(other, tri);
                const int p = current.vertex[e], d = other.vertex[j];
                if (inCircle(current.vertex[0], current.vertex[1], current.vertex[2], d) > 0.0 &&
                    orient(p, d, edge[0]) * orient(p, d, edge[1]) < 0.0) {
                    flip(tri, e);
                    edge = {p, d};
                    changed = true;
                }
            }
        }
    }

    std::vector<Eigen::Vector2d> m_points;
    std::vector<Triangle> m_triangles;
    std::vector<int> m_vertexTriangle;
    std::unordered_set<std::uint64_t> m_constrained;
    int m_super = 0;
    int m_lastTriangle = 0;
    double m_extent = 1.0;
};

}  // namespace

std::vector<Eigen::Vector3i> constrainedDelaunay(
    const std::vector<Eigen::Vector2d>& points,
    const std::vector<std::array<int, 2>>& constraints) {
    if (points.size() < 3) {
        throw InvalidInputError("a triangulation needs at least three points (got " +
                                std::to_string(points.size()) + ")");
    }
    const auto count = static_cast<int>(points.size());
    for (const auto& c : constraints) {
        if (c[0] < 0 || c[0] >= count || c[1] < 0 || c[1] >= count) {
            throw InvalidInputError("a constraint names a point that does not exist");
        }
        if (c[0] == c[1]) {
            throw InvalidInputError("a constraint joins point " + std::to_string(c[0]) +
                                    " to itself");
        }
    }
    Triangulator triangulator(points);
    triangulator.insertAll();
    triangulator.recover(constraints);
    return triangulator.result();
}

}  // namespace rotafold
