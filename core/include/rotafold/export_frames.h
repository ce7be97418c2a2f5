#pragma once
// What every export starts from: the frames to export (key frames as stored, or frames of the
// evaluated motion), the whole sheet's mesh of a frame, and the mountain/valley assignment of the
// creases. Shared by the FOLD, mesh, crease-pattern and data exports.

#include <array>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "rotafold/project.h"
#include "rotafold/sampling.h"
#include "rotafold/segment_builder.h"
#include "rotafold/segment_edges.h"
#include "rotafold/sheet_mesh.h"

namespace rotafold {

// How an export meshes the paper: one sheet whose vertices move (sheet_mesh.h), or each
// segment's ruling-aligned mesh as it is in each frame (its own vertices and faces per frame).
enum class MeshLayout { Sheet, Pieces };
const char* meshLayoutName(MeshLayout layout);  // "sheet", "pieces"
// Throws InvalidInputError listing the accepted names.
MeshLayout meshLayoutFromName(const std::string& name);

// What a sheet-layout export made (sheet_mesh.h).
struct SheetReport {
    int vertices = 0, triangles = 0;  // 0: not the sheet layout
    double isometryError = 0.0;       // [mm], the largest over the frames, away from the seam
    double seamError = 0.0;           // [mm], the largest over the frames
};

struct ExportOptions {
    std::vector<int> keyFrames;  // indices into project.keyFrames, in export order
    // Or frames of the motion (0 … frameCount − 1), evaluated as the motion shows them; when
    // given, keyFrames is ignored.
    std::vector<int> frames;
    Sampling sampling = exportSampling();
    std::string creator = "Rotafold";
    MeshLayout mesh = MeshLayout::Sheet;
    SheetMeshOptions sheet;              // the sheet layout's resolution
    SheetReport* sheetReport = nullptr;  // filled by a sheet-layout export when given
    // Long exports (every frame of a motion): a flag that stops them with CancelledError, and
    // the frames evaluated so far (called from worker threads).
    const std::atomic<bool>* cancel = nullptr;
    std::function<void(int done, int total)> progress;
};

// One exported frame, built at the export sampling.
struct ExportedFrame {
    std::string title;  // the key frame's name, or "frame F"
    int keyIndex = -1;  // index into project.keyFrames, −1 for an interpolated frame
    int frame = 0;      // position in the motion
    FoldParameters fold;
    SegmentPose pose;  // as the motion shows the frame (re-optimised when the project says so)
    SegmentShape shape;
};

// The frames that `options` selects, in order. Throws InvalidInputError for an empty selection or
// an index out of range, CancelledError when options.cancel was set during the evaluation.
std::vector<ExportedFrame> collectExportFrames(const Project& project,
                                               const ExportOptions& options);

// The whole sheet of one frame: the N segments' meshes one after the other (segment-major, each
// with its own vertices: neighbouring segments may gap), flat and folded.
struct SheetMesh {
    std::vector<std::vector<int>> faces;  // counter-clockwise in the flat sheet
    std::vector<std::array<int, 2>> edges;
    std::vector<EdgeKind> edgeKinds;
    std::vector<double> edgeFoldAngles;   // [rad], MATH.md §1.6 sign (valley > 0)
    std::vector<Eigen::Vector2d> flat;    // [mm], the sheet's centre at the origin
    std::vector<Eigen::Vector3d> folded;  // [mm], posed
    std::vector<int> vertexSegment;
    std::vector<int> faceSegment;
    std::vector<Eigen::Vector3d> faceNormals;  // posed, unit (Newell)
    // The faces as triangles (triangulate(): the shorter diagonal of a quad), for formats that
    // only hold triangles.
    std::vector<Eigen::Vector3i> triangles;
    std::vector<int> triangleFace;
    int segmentCount = 0;
    int verticesPerSegment = 0;  // 0: one mesh whose vertices the segments share (the sheet)
};
SheetMesh sheetMesh(const SegmentShape& shape, const CreasePattern& pattern,
                    const SegmentPose& pose);

// The sheet layout of exported frames: the sheet mesh refined for all of them
// (sheetMeshForFrames) and each frame placed on it.
struct SheetExport {
    SheetTriangulation sheet;
    std::vector<SheetPlacement> placements;  // one per frame, in order
};
// Throws like sheetMeshForFrames (CancelledError when `cancel` is set).
SheetExport sheetExport(const SegmentBuilder& builder, const std::vector<ExportedFrame>& frames,
                        const SheetMeshOptions& options, SheetReport* report = nullptr,
                        const std::atomic<bool>* cancel = nullptr);

// The sheet mesh of one frame (or its thickened solid) in the shape the mesh writers take: the
// vertices shared by all segments (verticesPerSegment 0), triangles for faces.
SheetMesh sheetMeshOf(const SheetTriangulation& sheet, const SheetPlacement& placement);
SheetMesh solidMeshOf(const SheetTriangulation& sheet, const SolidMesh& solid);

// Mountain or valley of the two kinds of crease over the whole motion (+1 valley, −1 mountain):
// the central crease by the final key frame's fold, the boundary creases by the first key frame
// in which they are clearly folded but not folded flat (the opposite of the central crease when
// none is). Throws like makeBuilder.
struct CreaseAssignment {
    double centralSign = 1.0;
    double boundarySign = -1.0;
};
CreaseAssignment creaseAssignment(const Project& project, const SegmentBuilder& builder);

// A crease's fold angle [rad] as exports write it: its assignment's sign where the angle does
// not decide it (flat, or wrapped past ±π by a small penetration between segments).
double assignedFoldAngle(EdgeKind kind, double foldAngle, const CreaseAssignment& assignment);

}  // namespace rotafold
