#pragma once
// The folding motion as moving pictures: a numbered PNG sequence, an animated GIF (giflib, a
// palette of 256 colours per frame) or a video (FFmpeg's libraries: H.264 in .mp4/.mkv, VP9 in
// .webm, Theora in .ogv), rendered offscreen from a camera at a chosen size and frame rate.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rotafold/export_job.h"
#include "rotafold/motion.h"
#include "rotafold/project.h"
#include "rotafold/render/offscreen_renderer.h"

namespace rotafold::render {

enum class AnimationFormat { PngSequence, Gif, Video };

// From a file name: .png → a sequence, .gif, or a video container (.mp4, .mkv, .webm, .ogv).
// Throws InvalidInputError naming the accepted extensions.
AnimationFormat animationFormatFor(const std::filesystem::path& path);

// Writes the frames of one animation as they come; nothing is left behind when it is abandoned
// (destroyed before finish()) or fails: files appear only when finish() succeeds.
class AnimationWriter {
public:
    // `frameNumbers` name the PNG files (stem-FFFF.png) out of `frameCount`; fps sets the GIF's
    // delays and the video's rate. Throws InvalidInputError for bad sizes or rates (video needs
    // even sizes), Error when the encoder cannot start.
    AnimationWriter(AnimationFormat format, const std::filesystem::path& path, int width,
                    int height, double framesPerSecond, std::vector<int> frameNumbers,
                    int frameCount, bool loop = true);
    ~AnimationWriter();
    AnimationWriter(const AnimationWriter&) = delete;
    AnimationWriter& operator=(const AnimationWriter&) = delete;

    void add(const Image& image);  // throws Error when encoding fails
    // Closes the file(s) and returns what was written.
    std::vector<std::filesystem::path> finish();

    struct Encoder;

private:
    std::unique_ptr<Encoder> m_encoder;
};

// What the view draws over a frame: its crossings, collisions and gap (as the workbench).
FrameDiagnostics frameDiagnostics(const FrameResult& frame, bool showGap);
// Every copy of every evaluated frame: the camera frames the whole motion.
Eigen::AlignedBox3d motionBounds(const std::vector<FrameResult>& frames, int segmentCount);

struct AnimationOptions {
    int width = 960, height = 720;  // pixels
    double framesPerSecond = 24.0;
    std::vector<int> frames;           // the motion's frames to show, in order (empty: all)
    std::optional<CameraView> camera;  // empty: the default view framing the whole motion
    DisplayOptions display;
    bool gapColours = true;
    bool loop = true;  // GIF: play forever
    const std::atomic<bool>* cancel = nullptr;
    // Called with frames done, total (evaluation first, then rendering: 2 × frames in all).
    std::function<void(int done, int total)> progress;
};

// How the frames are drawn: from a camera (none: the default view framing every frame shown),
// with the 3D view's display options and gap colours.
struct AnimationView {
    std::optional<CameraView> camera;
    DisplayOptions display;
    bool gapColours = true;
};

// The one render loop of every animation export: draws the evaluated `results` of the motion's
// `frames` (an animation ExportJob's result, runExport) with `renderer` and writes them to `path`
// in the format its extension names. `progress(done, total)` after each frame; returning false
// stops the export (CancelledError; nothing is left behind). Runs on the renderer's thread (the
// GUI thread in the workbench). Throws InvalidInputError for bad settings, Error when encoding
// fails.
std::vector<std::filesystem::path> writeAnimation(
    OffscreenRenderer& renderer, const Project& project, const std::vector<int>& frames,
    const std::vector<FrameResult>& results, const std::filesystem::path& path,
    const AnimationSettings& settings, const AnimationView& view, int curveSegments,
    const std::function<bool(int done, int total)>& progress = {});

// An animation ExportJob run start to end on this thread: a renderer (first, so that without a
// display nothing is evaluated in vain), runExport's evaluation, writeAnimation. `format` must be
// the one `path`'s extension names. Throws Error without a display,
// CancelledError when cancelled (nothing written), InvalidInputError for bad options.
std::vector<std::filesystem::path> exportAnimation(const Project& project, AnimationFormat format,
                                                   const std::filesystem::path& path,
                                                   const Sampling& sampling,
                                                   const AnimationOptions& options);

}  // namespace rotafold::render
