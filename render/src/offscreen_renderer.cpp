#include "rotafold/render/offscreen_renderer.h"

#include <X11/Xlib.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <cstdlib>
#include <cstring>

#include "rotafold/error.h"

namespace rotafold::render {

bool displayAvailable(std::string* why) {
    const char* name = std::getenv("DISPLAY");
    if (!name || !*name) {
        if (why) {
            *why =
                "rendering needs a display and DISPLAY is not set: run the command under "
                "xvfb-run (e.g. xvfb-run -a rotafold-cli export …)";
        }
        return false;
    }
    Display* display = XOpenDisplay(name);
    if (!display) {
        if (why) {
            *why = std::string("rendering needs a display and ") + name +
                   " cannot be opened: run the command under xvfb-run";
        }
        return false;
    }
    XCloseDisplay(display);
    return true;
}

struct OffscreenRenderer::Impl {
    vtkNew<vtkRenderWindow> window;
    vtkNew<vtkRenderer> renderer;
    std::unique_ptr<SegmentScene> scene;
    int width = 0, height = 0;
};

OffscreenRenderer::OffscreenRenderer(int width, int height) : d(std::make_unique<Impl>()) {
    if (width < 16 || height < 16 || width > 8192 || height > 8192) {
        throw InvalidInputError("an animation frame must be 16 to 8192 pixels wide and high (got " +
                                std::to_string(width) + " × " + std::to_string(height) + ")");
    }
    std::string why;
    if (!displayAvailable(&why)) {
        throw Error(why);
    }
    d->width = width;
    d->height = height;
    d->window->SetOffScreenRendering(1);
    d->window->SetMultiSamples(0);
    d->window->SetSize(width, height);
    d->window->AddRenderer(d->renderer);
    d->scene = std::make_unique<SegmentScene>(d->renderer);
}

OffscreenRenderer::~OffscreenRenderer() {
    d->scene.reset();
    d->window->Finalize();
}

SegmentScene& OffscreenRenderer::scene() {
    return *d->scene;
}

void OffscreenRenderer::frameCamera(const Eigen::AlignedBox3d& bounds,
                                    const Eigen::Vector3d& towardsViewer,
                                    const Eigen::Vector3d& up) {
    render::frameCamera(d->renderer, bounds, towardsViewer, up);
}

void OffscreenRenderer::setCameraView(const CameraView& view) {
    render::setCameraView(d->renderer, view);
}

CameraView OffscreenRenderer::cameraView() const {
    return render::cameraView(d->renderer);
}

Image OffscreenRenderer::render() {
    d->renderer->ResetCameraClippingRange();
    d->window->Render();
    vtkNew<vtkUnsignedCharArray> pixels;
    // The back buffer holds the frame just rendered (front = 0).
    d->window->GetPixelData(0, 0, d->width - 1, d->height - 1, 0, pixels, 0);
    Image image;
    image.width = d->width;
    image.height = d->height;
    image.rgb.resize(static_cast<std::size_t>(d->width) * d->height * 3);
    const std::size_t row = static_cast<std::size_t>(d->width) * 3;
    // OpenGL's rows run from the bottom.
    for (int y = 0; y < d->height; ++y) {
        std::memcpy(image.rgb.data() + row * y, pixels->GetPointer(row * (d->height - 1 - y)), row);
    }
    return image;
}

}  // namespace rotafold::render
