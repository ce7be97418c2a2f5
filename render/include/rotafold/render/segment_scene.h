#pragma once
// The 3D scene of one frame, shared by the workbench's viewport and the offscreen renderer of
// animations, so that an exported animation looks like the view: the N posed copies of the
// segment in two-tone paper, mountain/valley creases, rulings, the gap along the boundary
// creases with its legend, crossing rulings and colliding faces in warning colours.
// No VTK type appears in this header (vtkRenderer is only declared).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

#include "rotafold/crease_pattern.h"
#include "rotafold/metrics.h"
#include "rotafold/segment_pose.h"
#include "rotafold/segment_shape.h"

class vtkRenderer;
class vtkProp;

namespace rotafold::render {

// 8-bit RGB.
using Colour = std::array<unsigned char, 3>;

namespace palette {
Colour frontPaper();
Colour highlightPaper();
Colour backPaper();
Colour mountain();
Colour valley();
Colour crossing();   // rulings that cross inside the paper
Colour collision();  // faces that pass through another face
// The gap legend's colour at `fraction` ∈ [0, 1] of its range (green → yellow → red).
Colour gap(double fraction);
}  // namespace palette

// What is wrong with a frame, drawn over the paper: crossing rulings, colliding faces, and the
// boundary creases coloured by the local gap to the neighbouring segment.
struct FrameDiagnostics {
    std::vector<RulingCrossing> crossings;
    std::vector<int> collidingFaces;   // faces of the segment (every copy, by symmetry)
    std::vector<double> gapArcLength;  // u of each gap sample along B+ [mm]
    std::vector<double> gapDistance;   // the gap there [mm]
    bool showGap = true;               // colour B+ by gap (with a legend) instead of by fold
};

// How the segments are drawn (View ▸ display options).
struct DisplayOptions {
    enum class OtherSegments { Solid, Wireframe, Hidden };  // Hidden: the paper's "ONE" mode
    int highlighted = 0;  // the segment drawn with its rulings (and tinted)
    OtherSegments others = OtherSegments::Solid;
    bool rulingsOnAll = false;  // draw the rulings of every copy, not only the highlighted one
};

// A camera as the view shows it (world coordinates, mm).
struct CameraView {
    Eigen::Vector3d position = Eigen::Vector3d(0.55, -0.75, 0.45);
    Eigen::Vector3d focalPoint = Eigen::Vector3d::Zero();
    Eigen::Vector3d viewUp = Eigen::Vector3d::UnitZ();
    double viewAngleDegrees = 30.0;
    bool parallel = false;
    double parallelScale = 1.0;
};

// The direction the workbench looks from by default.
inline Eigen::Vector3d defaultViewDirection() {
    return Eigen::Vector3d(0.55, -0.75, 0.45).normalized();
}

class SegmentScene {
public:
    // Sets up the renderer's background and lights; the scene adds its actors to it.
    explicit SegmentScene(vtkRenderer* renderer);
    ~SegmentScene();
    SegmentScene(const SegmentScene&) = delete;
    SegmentScene& operator=(const SegmentScene&) = delete;

    // Replaces what is shown with the N posed copies of a segment.
    void show(const CreasePattern& pattern, const SegmentShape& shape, const SegmentPose& pose,
              const FrameDiagnostics& diagnostics = {}, const DisplayOptions& display = {});
    void clear();

    // The upper end of the gap legend after the last show() [mm]; 0 without a legend.
    double gapLegendMaximum() const;
    // World position of mesh vertex `vertex` of copy `copy` as last shown, or NaN.
    Eigen::Vector3d shownVertex(int copy, int vertex) const;
    int shownCopyCount() const;
    const SegmentPose& shownPose() const;
    // Fits the camera's near and far planes to what is shown (without asking every actor for
    // its bounds, as vtkRenderer::ResetCameraClippingRange() does).
    void resetClippingRange();
    // The copy under display position (x, y) (pixels, origin bottom-left), or −1.
    int pickSegment(double x, double y) const;

private:
    void removeGapLegend();

    struct Impl;
    std::unique_ptr<Impl> d;
};

// Points the renderer's camera from `towardsViewer` with `up`, framing `bounds` (or, when it is
// empty, the actors shown).
void frameCamera(vtkRenderer* renderer, const Eigen::AlignedBox3d& bounds,
                 const Eigen::Vector3d& towardsViewer, const Eigen::Vector3d& up);
CameraView cameraView(vtkRenderer* renderer);
void setCameraView(vtkRenderer* renderer, const CameraView& view);

}  // namespace rotafold::render
