#pragma once
// Renders frames without a window on screen, for animations from the CLI and the workbench.
// Debian's VTK draws through GLX, so an X display is needed (a virtual one does: xvfb-run).

#include <memory>
#include <string>
#include <vector>

#include "rotafold/render/segment_scene.h"

namespace rotafold::render {

// An 8-bit RGB image, rows from the top.
struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

// Whether an X display can be opened; `why` says what is missing and what to do when not.
bool displayAvailable(std::string* why = nullptr);

class OffscreenRenderer {
public:
    // Throws Error without a display (the message says to use xvfb-run), InvalidInputError for a
    // size outside 16 … 8192 pixels.
    OffscreenRenderer(int width, int height);
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    SegmentScene& scene();
    void frameCamera(const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& towardsViewer,
                     const Eigen::Vector3d& up);
    void setCameraView(const CameraView& view);
    CameraView cameraView() const;
    Image render();

private:
    struct Impl;
    std::unique_ptr<Impl> d;
};

}  // namespace rotafold::render
