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

// Evaluates the motion at `sampling` and writes the animation. Throws Error without a display,
// CancelledError when cancelled (nothing written), InvalidInputError for bad options.
std::vector<std::filesystem::path> exportAnimation(const Project& project, AnimationFormat format,
                                                   const std::filesystem::path& path,
                                                   const Sampling& sampling,
                                                   const AnimationOptions& options);

}  // namespace rotafold::render
