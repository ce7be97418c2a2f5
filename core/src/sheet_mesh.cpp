#include "rotafold/sheet_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>

#include "plane_geometry.h"
#include "rotafold/constrained_delaunay.h"
#include "rotafold/error.h"

namespace rotafold {

namespace {

std::uint64_t edgeKey(int a, int b) {
    const auto lo = static_cast<std::uint64_t>(std::min(a, b));
    const auto hi = static_cast<std::uint64_t>(std::max(a, b));
    return (hi << 32) | lo;
}

// The outline polyline's point at loop position σ (the ruling-aligned mesh's outline is this
// polyline, so vertices placed on it lie on that mesh's outline).
Eigen::Vector2d loopPointAt(const BoundaryLoop& loop, double sigma) {
    const auto count = loop.points.size();
    sigma = std::clamp(sigma, 0.0, loop.perimeter);
    const auto it = std::upper_bound(loop.sigma.begin(), loop.sigma.end(), sigma);
    const auto k =
        static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - loop.sigma.begin(), 1)) - 1;
    const double start = loop.sigma[k];
    const double end = k + 1 < count ? loop.sigma[k + 1] : loop.perimeter;
    const Eigen::Vector2d& a = loop.points[k];
    const Eigen::Vector2d& b = loop.points[(k + 1) % count];
    const double t = end > start ? (sigma - start) / (end - start) : 0.0;
    return a + t * (b - a);
}

}  // namespace

void SheetMeshOptions::validate() const {
    const auto check = [](double value, const char* name) {
        if (!std::isfinite(value) || value < 0.2 || value > 100.0) {
            throw InvalidInputError(std::string("the sheet mesh's ") + name + " must be between " +
                                    "0.2 and 100 mm (got " + formatNumber(value) + ")");
        }
    };
    check(edgeLength, "edge length");
    if (creaseEdgeLength != 0.0) {
        check(creaseEdgeLength, "crease edge length");
        if (creaseEdgeLength > edgeLength) {
            throw InvalidInputError("the sheet mesh's crease edge length (" +
                                    formatNumber(creaseEdgeLength) +
                                    " mm) must not be longer than its edge length (" +
                                    formatNumber(edgeLength) + " mm)");
        }
    }
    if (!std::isfinite(isometryTolerance) || isometryTolerance <= 0.0) {
        throw InvalidInputError("the sheet mesh's isometry tolerance must be above 0 mm (got " +
                                formatNumber(isometryTolerance) + ")");
    }
    if (maxVertices < 1000 || maxVertices > 10000000) {
        throw InvalidInputError("the sheet mesh's vertex budget must be 1000 to 10 000 000 (got " +
                                std::to_string(maxVertices) + ")");
    }
    if (maxRefinement < 0 || maxRefinement > 6) {
        throw InvalidInputError("the sheet mesh refines its spacing 0 to 6 times (got " +
                                std::to_string(maxRefinement) + ")");
    }
}

int SheetSizing::levelAt(const Eigen::Vector2d& segmentPoint) const {
    if (levels.empty()) {
        return 0;
    }
    const Eigen::Vector2d q = (segmentPoint - origin) / cell;
    const int x = std::clamp(static_cast<int>(std::floor(q.x())), 0, columns - 1);
    const int y = std::clamp(static_cast<int>(std::floor(q.y())), 0, rows - 1);
    return levels[static_cast<std::size_t>(y) * columns + x];
}

int SheetSizing::maxLevel() const {
    return levels.empty() ? 0 : *std::max_element(levels.begin(), levels.end());
}

int SheetTriangulation::seamVertex(int segment, int j) const {
    return 1 + segment * vertexBlock + (j - 1);
}

int SheetTriangulation::segmentVertex(int segment, int v) const {
    return 1 + segment * vertexBlock + static_cast<int>(seamArcLength.size()) + v;
}

namespace {

// The polylines a lattice point must keep clear of (the crease at every sample, the outline),
// bucketed on a grid so that a point tests only the pieces near it.
class ConstraintDistance {
public:
    ConstraintDistance(const FlatCrease& crease, const BoundaryLoop& loop, double cell) {
        for (std::size_t i = 0; i + 1 < crease.position.size(); ++i) {
            m_pieces.push_back({crease.position[i], crease.position[i + 1]});
        }
        const auto count = loop.points.size();
        for (std::size_t k = 0; k < count; ++k) {
            m_pieces.push_back({loop.points[k], loop.points[(k + 1) % count]});
        }
        for (const auto& [a, b] : m_pieces) {
            m_box.extend(a);
            m_box.extend(b);
        }
        m_cell = cell;
        m_columns = std::max(1, static_cast<int>(std::ceil(m_box.sizes().x() / cell)) + 1);
        m_rows = std::max(1, static_cast<int>(std::ceil(m_box.sizes().y() / cell)) + 1);
        m_buckets.resize(static_cast<std::size_t>(m_columns) * m_rows);
        for (std::size_t piece = 0; piece < m_pieces.size(); ++piece) {
            const auto& [a, b] = m_pieces[piece];
            // Pieces are short against a cell (sample spacing or outline pieces) except the
            // straight boundary creases: walk along the piece.
            const int steps = 1 + static_cast<int>(std::ceil((b - a).norm() / (0.5 * cell)));
            int lastCell = -1;
            for (int s = 0; s <= steps; ++s) {
                const int c = cellIndex(a + (b - a) * (static_cast<double>(s) / steps));
                if (c != lastCell) {
                    m_buckets[c].push_back(static_cast<int>(piece));
                    lastCell = c;
                }
            }
        }
    }

    // Whether p lies nearer than `clearance` (at most one cell) to a piece.
    bool near(const Eigen::Vector2d& p, double clearance) const {
        const Eigen::Vector2d q = (p - m_box.min()) / m_cell;
        const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const int cx = x + dx, cy = y + dy;
                if (cx < 0 || cy < 0 || cx >= m_columns || cy >= m_rows) {
                    continue;
                }
                for (int piece : m_buckets[static_cast<std::size_t>(cy) * m_columns + cx]) {
                    if (pointSegmentDistance(p, m_pieces[piece].first, m_pieces[piece].second) <
                        clearance) {
                        return true;
                    }
                }
            }
        }
        return false;
    }

private:
    int cellIndex(const Eigen::Vector2d& p) const {
        const Eigen::Vector2d q = (p - m_box.min()) / m_cell;
        const int x = std::clamp(static_cast<int>(std::floor(q.x())), 0, m_columns - 1);
        const int y = std::clamp(static_cast<int>(std::floor(q.y())), 0, m_rows - 1);
        return y * m_columns + x;
    }

    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> m_pieces;
    Eigen::AlignedBox2d m_box;
    double m_cell = 1.0;
    int m_columns = 1, m_rows = 1;
    std::vector<std::vector<int>> m_buckets;
};

}  // namespace

SheetTriangulation triangulateSheet(const SegmentBuilder& builder, const SheetMeshOptions& options,
                                    const SheetSizing* sizing) {
    options.validate();
    const CreasePattern& pattern = builder.pattern();
    const BoundaryLoop& loop = pattern.loop();
    const FlatCrease& crease = builder.flatCrease();
    const int segments = pattern.segmentCount();
    const double h = options.edgeLength;
    const double hc = options.creaseSpacing();
    const Eigen::Matrix2d toNext = Eigen::Rotation2Dd(pattern.segmentAngle()).toRotationMatrix();
    const SheetSizing noSizing;
    const SheetSizing& sizes = sizing ? *sizing : noSizing;
    // The lattice spacing at a point, and the spacing along a crease or the rim there.
    const auto spacingAt = [&](const Eigen::Vector2d& p) {
        return h / static_cast<double>(1 << sizes.levelAt(p));
    };
    const auto lineSpacingAt = [&](const Eigen::Vector2d& p) { return std::min(hc, spacingAt(p)); };

    // === One segment's points, in segment coordinates ==========================================
    // 0: the apex; 1 … K: B− at u_j; K + 1 … 2K: B+ at u_j (B− turned onto it, so that the
    // copies meet exactly); then the crease, the rim, the lattice inside.
    const double boundaryLength = loop.sigma[loop.cornerMinus];
    double seamSpacing = hc;
    for (int k = 0; k <= 64; ++k) {
        seamSpacing =
            std::min(seamSpacing, lineSpacingAt(loopPointAt(loop, boundaryLength * k / 64)));
    }
    const int seamPieces =
        std::max(2, static_cast<int>(std::ceil(boundaryLength / seamSpacing - 1e-9)));
    std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero()};
    std::vector<double> seamArcLength;
    for (int j = 1; j <= seamPieces; ++j) {
        seamArcLength.push_back(boundaryLength * j / seamPieces);
        points.push_back(loopPointAt(loop, seamArcLength.back()));
    }
    for (int j = 1; j <= seamPieces; ++j) {
        points.push_back(toNext * points[j]);
    }
    const int firstOwn = 2 * seamPieces + 1;
    std::vector<SheetTriangulation::SegmentVertex> own;
    const auto addOwn = [&](const SheetTriangulation::SegmentVertex& vertex) {
        own.push_back(vertex);
        points.push_back(vertex.flat);
        return static_cast<int>(points.size()) - 1;
    };

    // The crease: steps of the local spacing along its samples' polyline (a vertex between two
    // samples lies on the chord that the ruling-aligned mesh has there too).
    const auto sampleCount = static_cast<int>(crease.position.size());
    const double creaseLength = crease.arcLength.back();
    const auto creasePoint = [&](double s) {
        const double step = creaseLength / (sampleCount - 1);
        const int i = std::clamp(static_cast<int>(std::floor(s / step)), 0, sampleCount - 2);
        const double t = std::clamp(s / step - i, 0.0, 1.0);
        SheetTriangulation::SegmentVertex vertex;
        vertex.kind = SheetVertexKind::Crease;
        if (t >= 1.0 - 1e-9) {
            vertex.creaseSample = i + 1;
        } else if (t <= 1e-9) {
            vertex.creaseSample = i;
        } else {
            vertex.creaseSample = i;
            vertex.creaseFraction = t;
        }
        const int a = vertex.creaseSample;
        vertex.flat = vertex.creaseFraction == 0.0
                          ? crease.position[a]
                          : ((1.0 - t) * crease.position[a] + t * crease.position[a + 1]).eval();
        return vertex;
    };
    std::vector<int> creaseVertices{0};  // template indices along the crease, apex first
    {
        std::vector<double> stations;
        double s = 0.0;
        while (true) {
            const double step = lineSpacingAt(creasePoint(s).flat);
            if (creaseLength - s < 1.5 * step) {
                if (creaseLength - s > 0.75 * step) {
                    stations.push_back(0.5 * (s + creaseLength));
                }
                break;
            }
            s += step;
            stations.push_back(s);
        }
        for (double station : stations) {
            creaseVertices.push_back(addOwn(creasePoint(station)));
        }
        SheetTriangulation::SegmentVertex end;
        end.kind = SheetVertexKind::Crease;
        end.creaseSample = sampleCount - 1;
        end.flat = crease.position.back();
        creaseVertices.push_back(addOwn(end));
    }
    const int creaseEnd = creaseVertices.back();

    // The rim, C− … crease end … C+, in steps of the local spacing.
    std::vector<int> rimChain{seamPieces};
    const auto addRim = [&](double sigma0, double sigma1) {
        double sigma = sigma0;
        while (true) {
            const double step = spacingAt(loopPointAt(loop, sigma));
            if (sigma1 - sigma < 1.5 * step) {
                if (sigma1 - sigma > 0.75 * step) {
                    rimChain.push_back(addOwn({SheetVertexKind::Free, 0, 0.0,
                                               loopPointAt(loop, 0.5 * (sigma + sigma1))}));
                }
                return;
            }
            sigma += step;
            rimChain.push_back(addOwn({SheetVertexKind::Free, 0, 0.0, loopPointAt(loop, sigma)}));
        }
    };
    addRim(loop.sigma[loop.cornerMinus], pattern.creaseEndSigma());
    rimChain.push_back(creaseEnd);
    addRim(pattern.creaseEndSigma(), loop.sigma[loop.cornerPlus]);
    rimChain.push_back(2 * seamPieces);

    // Inside: the triangular lattice of the local spacing, kept 0.55 of it from the creases and
    // the outline. The lattices of spacings h/2^L are nested, so refined cells add points between
    // the coarse ones without crowding them.
    Eigen::AlignedBox2d box;
    for (const Eigen::Vector2d& p : loop.points) {
        box.extend(p);
    }
    const int finest = sizes.maxLevel();
    const double fineStep = h / static_cast<double>(1 << finest);
    const double rowStep = fineStep * std::sqrt(3.0) / 2.0;
    const double candidates =
        std::ceil(box.sizes().x() / fineStep + 1.0) * std::ceil(box.sizes().y() / rowStep + 1.0);
    if (candidates > 5e7) {
        throw InvalidInputError("the sheet mesh would be too fine (a spacing of " +
                                formatNumber(fineStep) + " mm over a " +
                                formatNumber(box.sizes().maxCoeff()) +
                                " mm segment); use a longer edge length or fewer refinements");
    }
    const ConstraintDistance constraintDistance(crease, loop, 0.6 * h);
    for (int row = 0; box.min().y() + row * rowStep <= box.max().y(); ++row) {
        const double y = box.min().y() + row * rowStep;
        const double offset = row % 2 ? 0.5 * fineStep : 0.0;
        for (int column = 0; box.min().x() + offset + column * fineStep <= box.max().x();
             ++column) {
            const Eigen::Vector2d p(box.min().x() + offset + column * fineStep, y);
            const int level = sizes.levelAt(p);
            // On the lattice of level L: rows multiple of m = 2^(finest − L), columns shifted by
            // m/2 on the coarse lattice's odd rows.
            const int m = 1 << (finest - level);
            if (row % m != 0 || (m > 1 && (column - ((row / m) % 2 ? m / 2 : 0)) % m != 0)) {
                continue;
            }
            const double spacing = h / static_cast<double>(1 << level);
            if (pattern.contains(p) && !constraintDistance.near(p, 0.55 * spacing)) {
                addOwn({SheetVertexKind::Free, 0, 0.0, p});
            }
        }
    }

    // The constraints: the two boundary creases, the rim and the central crease.
    std::vector<std::array<int, 2>> constraints;
    std::unordered_map<std::uint64_t, EdgeKind> constraintKind;
    const auto constrain = [&](int a, int b, EdgeKind kind) {
        constraints.push_back({a, b});
        constraintKind.emplace(edgeKey(a, b), kind);
    };
    for (int j = 0; j < seamPieces; ++j) {
        constrain(j, j + 1, EdgeKind::BoundaryCrease);
        constrain(j == 0 ? 0 : seamPieces + j, seamPieces + j + 1, EdgeKind::BoundaryCrease);
    }
    for (std::size_t r = 0; r + 1 < rimChain.size(); ++r) {
        constrain(rimChain[r], rimChain[r + 1], EdgeKind::PaperEdge);
    }
    for (std::size_t c = 0; c + 1 < creaseVertices.size(); ++c) {
        constrain(creaseVertices[c], creaseVertices[c + 1], EdgeKind::CentralCrease);
    }
    const std::vector<Eigen::Vector3i> all = constrainedDelaunay(points, constraints);

    // Keep the triangles inside the segment: those reached from the central crease without
    // crossing a constraint.
    std::unordered_map<std::uint64_t, std::array<int, 2>> edgeTriangles;
    for (std::size_t t = 0; t < all.size(); ++t) {
        for (int i = 0; i < 3; ++i) {
            auto [it, added] =
                edgeTriangles.try_emplace(edgeKey(all[t][i], all[t][(i + 1) % 3]),
                                          std::array<int, 2>{static_cast<int>(t), -1});
            if (!added) {
                it->second[1] = static_cast<int>(t);
            }
        }
    }
    std::vector<char> inside(all.size(), 0);
    std::vector<int> stack;
    for (std::size_t c = 0; c + 1 < creaseVertices.size(); ++c) {
        for (int t : edgeTriangles.at(edgeKey(creaseVertices[c], creaseVertices[c + 1]))) {
            if (t >= 0) {
                stack.push_back(t);
            }
        }
    }
    while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        if (inside[t]) {
            continue;
        }
        inside[t] = 1;
        for (int i = 0; i < 3; ++i) {
            const std::uint64_t key = edgeKey(all[t][i], all[t][(i + 1) % 3]);
            if (constraintKind.count(key)) {
                continue;
            }
            for (int other : edgeTriangles.at(key)) {
                if (other >= 0 && !inside[other]) {
                    stack.push_back(other);
                }
            }
        }
    }
    std::vector<Eigen::Vector3i> segmentTriangles;
    for (std::size_t t = 0; t < all.size(); ++t) {
        if (!inside[t]) {
            continue;
        }
        const Eigen::Vector2d centroid =
            (points[all[t][0]] + points[all[t][1]] + points[all[t][2]]) / 3.0;
        if (!pattern.contains(centroid)) {
            throw GeometryError(
                "the sheet mesh leaks out of the segment (its outline or crease is not closed "
                "in the triangulation); try another edge length");
        }
        segmentTriangles.push_back(all[t]);
    }

    // === The whole sheet: N copies sharing the apex and their boundary creases ==================
    SheetTriangulation sheet;
    sheet.segmentCount = segments;
    sheet.options = options;
    sheet.sizing = sizes;
    sheet.seamArcLength = seamArcLength;
    sheet.segmentVertices = own;
    sheet.vertexBlock = seamPieces + static_cast<int>(own.size());
    const int count = 1 + segments * sheet.vertexBlock;
    sheet.flat.assign(count, Eigen::Vector2d::Zero());
    sheet.vertexKind.assign(count, SheetVertexKind::Apex);
    sheet.vertexSegment.assign(count, 0);
    const auto globalIndex = [&](int segment, int v) {
        if (v == 0) {
            return 0;
        }
        if (v <= seamPieces) {
            return sheet.seamVertex((segment + segments - 1) % segments, v);
        }
        if (v < firstOwn) {
            return sheet.seamVertex(segment, v - seamPieces);
        }
        return sheet.segmentVertex(segment, v - firstOwn);
    };
    std::unordered_map<std::uint64_t, EdgeKind> kindOf;
    for (int k = 0; k < segments; ++k) {
        const Eigen::Matrix2d spin =
            Eigen::Rotation2Dd(pattern.segmentAngle() * k).toRotationMatrix();
        for (int v = 1; v < static_cast<int>(points.size()); ++v) {
            if (v <= seamPieces) {
                continue;  // B− of k is B+ of k − 1
            }
            const int g = globalIndex(k, v);
            sheet.flat[g] = spin * points[v];
            sheet.vertexKind[g] = v < firstOwn ? SheetVertexKind::Seam : own[v - firstOwn].kind;
            sheet.vertexSegment[g] = k;
        }
        for (const Eigen::Vector3i& t : segmentTriangles) {
            sheet.triangles.emplace_back(globalIndex(k, t[0]), globalIndex(k, t[1]),
                                         globalIndex(k, t[2]));
            sheet.triangleSegment.push_back(k);
        }
        for (const auto& [key, kind] : constraintKind) {
            const int a = static_cast<int>(key & 0xffffffffu), b = static_cast<int>(key >> 32);
            kindOf[edgeKey(globalIndex(k, a), globalIndex(k, b))] = kind;
        }
    }
    std::unordered_map<std::uint64_t, int> edgeIndex;
    for (std::size_t t = 0; t < sheet.triangles.size(); ++t) {
        for (int i = 0; i < 3; ++i) {
            const int a = sheet.triangles[t][i], b = sheet.triangles[t][(i + 1) % 3];
            const auto [it, added] =
                edgeIndex.try_emplace(edgeKey(a, b), static_cast<int>(sheet.edges.size()));
            if (added) {
                sheet.edges.push_back({a, b});
                sheet.edgeTriangles.push_back({static_cast<int>(t), -1});
                const auto kind = kindOf.find(edgeKey(a, b));
                sheet.edgeKinds.push_back(kind == kindOf.end() ? EdgeKind::Join : kind->second);
            } else {
                ROTAFOLD_ASSERT(sheet.edgeTriangles[it->second][1] < 0,
                                "a sheet mesh edge in three triangles");
                sheet.edgeTriangles[it->second][1] = static_cast<int>(t);
            }
        }
    }
    for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
        const bool border = sheet.edgeTriangles[e][1] < 0;
        ROTAFOLD_ASSERT(border == (sheet.edgeKinds[e] == EdgeKind::PaperEdge),
                        "the sheet mesh is not stitched along its boundary creases");
    }
    return sheet;
}

// === Placing the sheet in a frame ===========================================================

namespace {

// The ruling-aligned mesh's triangles in the flat pattern, bucketed on a grid for point location.
class FlatTriangleGrid {
public:
    FlatTriangleGrid(const SegmentShape& shape, const Triangulation& triangulation)
        : m_shape(shape), m_triangles(triangulation.triangles) {
        for (const Eigen::Vector2d& p : shape.vertices2d) {
            m_box.extend(p);
        }
        const double area = std::max(m_box.sizes().prod(), 1e-12);
        m_cell =
            std::max(std::sqrt(area / std::max<std::size_t>(m_triangles.size(), 1)) * 1.5, 1e-9);
        m_columns = std::max(1, static_cast<int>(std::ceil(m_box.sizes().x() / m_cell)));
        m_rows = std::max(1, static_cast<int>(std::ceil(m_box.sizes().y() / m_cell)));
        std::vector<int> counts(static_cast<std::size_t>(m_columns) * m_rows + 1, 0);
        const auto forCells = [&](const Eigen::Vector3i& t, auto&& visit) {
            Eigen::AlignedBox2d box;
            for (int c = 0; c < 3; ++c) {
                box.extend(shape.vertices2d[t[c]]);
            }
            const auto [x0, y0] = cellOf(box.min());
            const auto [x1, y1] = cellOf(box.max());
            for (int y = y0; y <= y1; ++y) {
                for (int x = x0; x <= x1; ++x) {
                    visit(y * m_columns + x);
                }
            }
        };
        for (const Eigen::Vector3i& t : m_triangles) {
            forCells(t, [&](int cell) { ++counts[cell + 1]; });
        }
        for (std::size_t c = 1; c < counts.size(); ++c) {
            counts[c] += counts[c - 1];
        }
        m_start = counts;
        m_entries.resize(counts.back());
        for (std::size_t t = 0; t < m_triangles.size(); ++t) {
            forCells(m_triangles[t],
                     [&](int cell) { m_entries[counts[cell]++] = static_cast<int>(t); });
        }
    }

    // The 3D point of flat point p, and how far p lay outside the nearest triangle.
    Eigen::Vector3d map(const Eigen::Vector2d& p, double& outside) const {
        const auto [x, y] = cellOf(p);
        const int cell = y * m_columns + x;
        int best = -1;
        double bestMargin = -std::numeric_limits<double>::infinity();
        Eigen::Vector3d bestWeights = Eigen::Vector3d::Zero();
        for (int k = m_start[cell]; k < m_start[cell + 1]; ++k) {
            Eigen::Vector3d weights;
            if (barycentric(m_entries[k], p, weights) && weights.minCoeff() > bestMargin) {
                bestMargin = weights.minCoeff();
                best = m_entries[k];
                bestWeights = weights;
            }
        }
        outside = 0.0;
        if (best < 0 || bestMargin < -1e-9) {
            // Outside every face near it (rulings that cross leave gaps): the nearest triangle's
            // plane, extended.
            double nearest = std::numeric_limits<double>::infinity();
            for (std::size_t t = 0; t < m_triangles.size(); ++t) {
                Eigen::Vector3d weights;
                if (!barycentric(static_cast<int>(t), p, weights)) {
                    continue;
                }
                double distance = 0.0;
                if (weights.minCoeff() < 0.0) {
                    distance = std::numeric_limits<double>::infinity();
                    for (int c = 0; c < 3; ++c) {
                        distance = std::min(
                            distance,
                            pointSegmentDistance(p, m_shape.vertices2d[m_triangles[t][c]],
                                                 m_shape.vertices2d[m_triangles[t][(c + 1) % 3]]));
                    }
                }
                if (distance < nearest) {
                    nearest = distance;
                    best = static_cast<int>(t);
                    bestWeights = weights;
                }
            }
            ROTAFOLD_ASSERT(best >= 0, "the segment mesh has no usable triangle");
            outside = nearest;
        }
        const Eigen::Vector3i& t = m_triangles[best];
        return bestWeights[0] * m_shape.vertices3d[t[0]] +
               bestWeights[1] * m_shape.vertices3d[t[1]] +
               bestWeights[2] * m_shape.vertices3d[t[2]];
    }

private:
    std::pair<int, int> cellOf(const Eigen::Vector2d& p) const {
        const Eigen::Vector2d q = (p - m_box.min()) / m_cell;
        return {std::clamp(static_cast<int>(std::floor(q.x())), 0, m_columns - 1),
                std::clamp(static_cast<int>(std::floor(q.y())), 0, m_rows - 1)};
    }
    bool barycentric(int triangle, const Eigen::Vector2d& p, Eigen::Vector3d& weights) const {
        const Eigen::Vector3i& t = m_triangles[triangle];
        const Eigen::Vector2d& a = m_shape.vertices2d[t[0]];
        const Eigen::Vector2d u = m_shape.vertices2d[t[1]] - a;
        const Eigen::Vector2d v = m_shape.vertices2d[t[2]] - a;
        const Eigen::Vector2d w = p - a;
        const double determinant = u.x() * v.y() - u.y() * v.x();
        if (std::abs(determinant) <= 1e-14 * (u.squaredNorm() + v.squaredNorm())) {
            return false;  // a sliver: its neighbours cover the same paper
        }
        const double b1 = (w.x() * v.y() - w.y() * v.x()) / determinant;
        const double b2 = (u.x() * w.y() - u.y() * w.x()) / determinant;
        weights = {1.0 - b1 - b2, b1, b2};
        return true;
    }

    const SegmentShape& m_shape;
    const std::vector<Eigen::Vector3i>& m_triangles;
    Eigen::AlignedBox2d m_box;
    double m_cell = 1.0;
    int m_columns = 1, m_rows = 1;
    std::vector<int> m_start, m_entries;
};

}  // namespace

SheetPlacement placeSheet(const SheetTriangulation& sheet, const SegmentShape& shape,
                          const SegmentPose& pose) {
    const int segments = sheet.segmentCount;
    ROTAFOLD_ASSERT(shape.creaseSampleCount > 0 && !shape.leftBoundary.points.empty() &&
                        !shape.rightBoundary.points.empty(),
                    "the sheet mesh needs a built segment");
    std::vector<Eigen::Isometry3d> copies;
    for (int k = 0; k < segments; ++k) {
        copies.push_back(segmentCopyTransform(pose, k, segments));
    }
    SheetPlacement placement;
    placement.vertices.assign(sheet.flat.size(), Eigen::Vector3d::Zero());

    // One segment's own vertices in segment coordinates.
    const Triangulation triangulation = triangulate(shape);
    const FlatTriangleGrid grid(shape, triangulation);
    std::vector<Eigen::Vector3d> local(sheet.segmentVertices.size());
    for (std::size_t v = 0; v < local.size(); ++v) {
        const SheetTriangulation::SegmentVertex& vertex = sheet.segmentVertices[v];
        if (vertex.kind == SheetVertexKind::Crease) {
            ROTAFOLD_ASSERT(vertex.creaseSample + (vertex.creaseFraction > 0.0 ? 1 : 0) <
                                shape.creaseSampleCount,
                            "the segment was built at another sampling than the sheet mesh");
            const double t = vertex.creaseFraction;
            local[v] = t == 0.0 ? shape.vertices3d[vertex.creaseSample]
                                : ((1.0 - t) * shape.vertices3d[vertex.creaseSample] +
                                   t * shape.vertices3d[vertex.creaseSample + 1])
                                      .eval();
        } else {
            double outside = 0.0;
            local[v] = grid.map(vertex.flat, outside);
            placement.outsideDistance = std::max(placement.outsideDistance, outside);
        }
    }
    for (int k = 0; k < segments; ++k) {
        for (std::size_t v = 0; v < local.size(); ++v) {
            placement.vertices[sheet.segmentVertex(k, static_cast<int>(v))] = copies[k] * local[v];
        }
    }
    // The seams: B+(u) of segment k and B−(u) of segment k + 1 are the same paper.
    const auto seamCount = static_cast<int>(sheet.seamArcLength.size());
    for (int j = 1; j <= seamCount; ++j) {
        const double u = sheet.seamArcLength[j - 1];
        const Eigen::Vector3d left = shape.leftBoundary.pointAt(u);
        const Eigen::Vector3d right = shape.rightBoundary.pointAt(u);
        for (int k = 0; k < segments; ++k) {
            const Eigen::Vector3d own = copies[k] * left;
            const Eigen::Vector3d next = copies[(k + 1) % segments] * right;
            placement.vertices[sheet.seamVertex(k, j)] = 0.5 * (own + next);
            placement.seamError = std::max(placement.seamError, 0.5 * (own - next).norm());
        }
    }
    Eigen::Vector3d apex = Eigen::Vector3d::Zero();
    for (int k = 0; k < segments; ++k) {
        apex += copies[k] * shape.vertices3d[0];
    }
    apex /= segments;
    for (int k = 0; k < segments; ++k) {
        placement.apexError =
            std::max(placement.apexError, (copies[k] * shape.vertices3d[0] - apex).norm());
    }
    placement.vertices[0] = apex;

    // The creases' fold angles between the sheet's own triangles (MATH.md §1.6 sign).
    const auto normalOf = [&](int t) {
        const Eigen::Vector3i& tri = sheet.triangles[t];
        const Eigen::Vector3d& a = placement.vertices[tri[0]];
        return (placement.vertices[tri[1]] - a)
            .cross(placement.vertices[tri[2]] - a)
            .normalized()
            .eval();
    };
    placement.edgeFoldAngles.assign(sheet.edges.size(), 0.0);
    for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
        const EdgeKind kind = sheet.edgeKinds[e];
        if (kind != EdgeKind::CentralCrease && kind != EdgeKind::BoundaryCrease) {
            continue;
        }
        const Eigen::Vector3d nL = normalOf(sheet.edgeTriangles[e][0]);
        const Eigen::Vector3d nR = normalOf(sheet.edgeTriangles[e][1]);
        const Eigen::Vector3d along =
            (placement.vertices[sheet.edges[e][1]] - placement.vertices[sheet.edges[e][0]])
                .normalized();
        placement.edgeFoldAngles[e] = std::atan2(nR.cross(nL).dot(along), nL.dot(nR));
    }
    return placement;
}

double sheetIsometryError(const SheetTriangulation& sheet, const SheetPlacement& placement,
                          bool awayFromSeam) {
    double worst = 0.0;
    for (const auto& [a, b] : sheet.edges) {
        if (awayFromSeam && (sheet.vertexKind[a] == SheetVertexKind::Seam ||
                             sheet.vertexKind[a] == SheetVertexKind::Apex ||
                             sheet.vertexKind[b] == SheetVertexKind::Seam ||
                             sheet.vertexKind[b] == SheetVertexKind::Apex)) {
            continue;
        }
        const double folded = (placement.vertices[a] - placement.vertices[b]).norm();
        const double flat = (sheet.flat[a] - sheet.flat[b]).norm();
        worst = std::max(worst, std::abs(folded - flat));
    }
    return worst;
}

// === Refinement for the frames =============================================================

SheetTriangulation sheetMeshForFrames(const SegmentBuilder& builder,
                                      const SheetMeshOptions& options,
                                      const std::vector<const SegmentShape*>& frames,
                                      const std::atomic<bool>* cancel) {
    options.validate();
    const BoundaryLoop& loop = builder.pattern().loop();
    const double h = options.edgeLength;
    Eigen::AlignedBox2d box;
    for (const Eigen::Vector2d& p : loop.points) {
        box.extend(p);
    }
    SheetSizing sizing;
    sizing.origin = box.min();
    sizing.cell = h;
    sizing.columns = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / h)) + 1);
    sizing.rows = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / h)) + 1);
    sizing.levels.assign(static_cast<std::size_t>(sizing.columns) * sizing.rows, 0);
    const double tolerance = options.isometryTolerance;
    const FlatCrease& crease = builder.flatCrease();
    const double facetWidth = crease.arcLength.back() / static_cast<double>(std::max<std::size_t>(
                                                            crease.arcLength.size() - 1, 1));
    const int maxLevel = std::clamp(
        static_cast<int>(std::floor(std::log2(h / (0.25 * facetWidth)))), 0, options.maxRefinement);
    const SegmentPose identity;
    double previousError = 0.0;
    for (int pass = 0;; ++pass) {
        SheetTriangulation sheet = triangulateSheet(builder, options, &sizing);
        // Every segment is a rigid copy of segment 0, so its edges' errors are segment 0's.
        std::vector<double> error(sheet.edges.size(), 0.0);
        for (const SegmentShape* shape : frames) {
            if (cancel && cancel->load()) {
                throw CancelledError();
            }
            const SheetPlacement placement = placeSheet(sheet, *shape, identity);
            for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
                const auto [a, b] = sheet.edges[e];
                if (sheet.triangleSegment[sheet.edgeTriangles[e][0]] != 0 ||
                    sheet.vertexKind[a] == SheetVertexKind::Seam ||
                    sheet.vertexKind[a] == SheetVertexKind::Apex ||
                    sheet.vertexKind[b] == SheetVertexKind::Seam ||
                    sheet.vertexKind[b] == SheetVertexKind::Apex) {
                    continue;
                }
                const double folded = (placement.vertices[a] - placement.vertices[b]).norm();
                const double flat = (sheet.flat[a] - sheet.flat[b]).norm();
                error[e] = std::max(error[e], std::abs(folded - flat));
            }
        }
        sheet.refinedIsometryError =
            frames.empty() ? 0.0 : *std::max_element(error.begin(), error.end());
        if (sheet.refinedIsometryError <= tolerance || pass >= maxLevel) {
            return sheet;
        }
        // Halving the spacing shortens a chord over a smooth bend 8 times less; where it gained
        // less than 2.5 times, the error comes from the facets of a coarse sampling folding at
        // their edges (a chord over a fold loses in proportion to its length), which a finer
        // sheet mesh cannot remove: a finer sampling can.
        if (pass > 0 && previousError < 2.5 * sheet.refinedIsometryError) {
            return sheet;
        }
        previousError = sheet.refinedIsometryError;
        // A chord's shortening grows with the cube of its length (ℓ³κ²/24): halve the spacing
        // around an edge ⌈log2 ∛(error/tolerance)⌉ times.
        std::vector<int> levels = sizing.levels;
        bool changed = false;
        for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
            if (error[e] <= tolerance) {
                continue;
            }
            const int extra = std::max(
                1, static_cast<int>(std::ceil(std::log2(std::cbrt(error[e] / tolerance)) - 1e-9)));
            const Eigen::Vector2d a = sheet.flat[sheet.edges[e][0]];
            const Eigen::Vector2d b = sheet.flat[sheet.edges[e][1]];
            const int level = std::min(maxLevel, sizing.levelAt(0.5 * (a + b)) + extra);
            for (const Eigen::Vector2d& p : {a, b, (0.5 * (a + b)).eval()}) {
                const Eigen::Vector2d q = (p - sizing.origin) / sizing.cell;
                const int x = static_cast<int>(std::floor(q.x())),
                          y = static_cast<int>(std::floor(q.y()));
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int cx = x + dx, cy = y + dy;
                        if (cx < 0 || cy < 0 || cx >= sizing.columns || cy >= sizing.rows) {
                            continue;
                        }
                        int& cell = levels[static_cast<std::size_t>(cy) * sizing.columns + cx];
                        if (cell < level) {
                            cell = level;
                            changed = true;
                        }
                    }
                }
            }
        }
        if (!changed) {
            return sheet;  // everything that misses is refined as far as allowed
        }
        // Neighbouring cells differ by one halving at most, so the mesh grades.
        for (bool graded = false; !graded;) {
            graded = true;
            for (int y = 0; y < sizing.rows; ++y) {
                for (int x = 0; x < sizing.columns; ++x) {
                    int& cell = levels[static_cast<std::size_t>(y) * sizing.columns + x];
                    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                        const int cx = x + dx, cy = y + dy;
                        if (cx < 0 || cy < 0 || cx >= sizing.columns || cy >= sizing.rows) {
                            continue;
                        }
                        const int neighbour =
                            levels[static_cast<std::size_t>(cy) * sizing.columns + cx];
                        if (cell < neighbour - 1) {
                            cell = neighbour - 1;
                            graded = false;
                        }
                    }
                }
            }
        }
        // The lattice's vertices the refined sizing would give (2/√3 per spacing² of paper).
        double estimate = 0.0;
        for (int y = 0; y < sizing.rows; ++y) {
            for (int x = 0; x < sizing.columns; ++x) {
                const Eigen::Vector2d centre =
                    sizing.origin + sizing.cell * Eigen::Vector2d(x + 0.5, y + 0.5);
                if (builder.pattern().contains(centre)) {
                    const double spacing =
                        h / static_cast<double>(
                                1 << levels[static_cast<std::size_t>(y) * sizing.columns + x]);
                    estimate +=
                        2.0 / std::sqrt(3.0) * (sizing.cell * sizing.cell) / (spacing * spacing);
                }
            }
        }
        if (estimate * builder.pattern().segmentCount() > options.maxVertices) {
            return sheet;  // refined as far as the budget allows
        }
        sizing.levels = std::move(levels);
    }
}

// === Thickening =============================================================================

SolidMesh thickenSheet(const SheetTriangulation& sheet, const SheetPlacement& placement,
                       double thickness) {
    if (!std::isfinite(thickness) || thickness <= 0.0) {
        throw InvalidInputError(
            "the paper thickness must be a positive number of millimetres (got " +
            formatNumber(thickness) + ")");
    }
    const auto count = static_cast<int>(placement.vertices.size());
    std::vector<Eigen::Vector3d> faceNormals;
    std::vector<Eigen::Vector3d> vertexNormals(count, Eigen::Vector3d::Zero());
    for (const Eigen::Vector3i& t : sheet.triangles) {
        const Eigen::Vector3d& a = placement.vertices[t[0]];
        const Eigen::Vector3d weighted =
            (placement.vertices[t[1]] - a).cross(placement.vertices[t[2]] - a);
        faceNormals.push_back(weighted.normalized());
        for (int c = 0; c < 3; ++c) {
            vertexNormals[t[c]] += weighted;  // area-weighted
        }
    }
    // The offset that moves each incident triangle's plane by half the thickness: 1/cos of the
    // largest angle to them, at most 4 (at a crease folded nearly flat the layers would spike).
    std::vector<double> reach(count, 1.0);
    for (Eigen::Vector3d& n : vertexNormals) {
        n.normalize();
    }
    for (std::size_t t = 0; t < sheet.triangles.size(); ++t) {
        for (int c = 0; c < 3; ++c) {
            const int v = sheet.triangles[t][c];
            const double cosine = vertexNormals[v].dot(faceNormals[t]);
            reach[v] = std::max(reach[v], 1.0 / std::max(cosine, 0.25));
        }
    }
    SolidMesh solid;
    solid.vertices.resize(2 * count);
    for (int v = 0; v < count; ++v) {
        const Eigen::Vector3d offset = 0.5 * thickness * reach[v] * vertexNormals[v];
        solid.vertices[v] = placement.vertices[v] + offset;          // the front
        solid.vertices[v + count] = placement.vertices[v] - offset;  // the back
    }
    for (const Eigen::Vector3i& t : sheet.triangles) {
        solid.triangles.push_back(t);
        solid.triangles.emplace_back(t[0] + count, t[2] + count, t[1] + count);
    }
    // The wall along the paper's edge; a→b runs counter-clockwise in the front triangle.
    for (std::size_t e = 0; e < sheet.edges.size(); ++e) {
        if (sheet.edgeKinds[e] != EdgeKind::PaperEdge) {
            continue;
        }
        const int a = sheet.edges[e][0], b = sheet.edges[e][1];
        solid.triangles.emplace_back(b, a, a + count);
        solid.triangles.emplace_back(b, a + count, b + count);
    }
    return solid;
}

MeshTopologyReport meshTopology(const std::vector<Eigen::Vector3i>& triangles) {
    // Per undirected edge: how often each direction occurs.
    std::unordered_map<std::uint64_t, std::array<int, 2>> uses;
    MeshTopologyReport report;
    for (const Eigen::Vector3i& t : triangles) {
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
            ++report.degenerateTriangles;
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            const int a = t[i], b = t[(i + 1) % 3];
            ++uses[edgeKey(a, b)][a < b ? 0 : 1];
        }
    }
    report.edges = static_cast<int>(uses.size());
    for (const auto& [key, count] : uses) {
        const int total = count[0] + count[1];
        if (total == 1) {
            ++report.boundaryEdges;
        } else if (total > 2) {
            ++report.nonManifoldEdges;
        } else if (count[0] != 1) {
            ++report.misorientedEdges;
        }
    }
    return report;
}

}  // namespace rotafold
