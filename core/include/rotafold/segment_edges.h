#pragma once
// The edges of a segment's mesh, classified for export and display: the central crease, the
// boundary creases, the paper edge and the flat edges along rulings, with their fold angles.

#include <vector>

#include "rotafold/crease_pattern.h"
#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

namespace rotafold {

enum class EdgeKind {
    CentralCrease,
    BoundaryCrease,
    PaperEdge,
    Ruling,
    Join,  // the sheet mesh's triangulation edges inside the paper (FOLD's "J", sheet_mesh.h)
};

struct SegmentEdge {
    int a = 0, b = 0;  // a→b runs counter-clockwise in its first face
    EdgeKind kind = EdgeKind::Ruling;
    // For a boundary crease: which one (B+ of this segment is B− of the next).
    LoopLabel outlinePart = LoopLabel::Edge;
    // [rad] in this frame: the mesh dihedral for the central crease, the dihedral to the
    // neighbouring segment for boundary creases (MATH.md §1.6 sign: valley > 0), else 0.
    double foldAngle = 0.0;
};

// Every edge of the segment's faces once. Edges of a single face lie on the outline: the paper
// edge or a boundary crease; edges between consecutive crease samples are the central crease;
// the rest run along rulings or fill regions.
std::vector<SegmentEdge> segmentEdges(const SegmentShape& shape, const CreasePattern& pattern,
                                      const SegmentPose& pose);

}  // namespace rotafold
