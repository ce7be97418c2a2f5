// Animations read back: the GIF's frames by giflib, the video's by FFmpeg's demuxer and
// decoder, the PNG sequence's files; a cancelled export leaves nothing. Needs a display (Xvfb).

#include <gif_lib.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include "core/test_support.h"
#include "rotafold/error.h"
#include "rotafold/project_file.h"
#include "rotafold/render/animation_export.h"

namespace rotafold {
namespace {

namespace fs = std::filesystem;

class AnimationExport : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        folder = fs::temp_directory_path() / ("rotafold-animation-" + std::to_string(::getpid()));
        fs::create_directories(folder);
    }
    static void TearDownTestSuite() { fs::remove_all(folder); }
    static Project tiny() { return readProjectFile(test::dataPath("export/tiny-sphere.rfold")); }
    static render::AnimationOptions options() {
        render::AnimationOptions o;
        o.width = 160;
        o.height = 120;
        o.framesPerSecond = 10.0;
        return o;
    }
    static inline fs::path folder;
};

TEST_F(AnimationExport, GifHasOneImagePerFrameAtItsSizeAndRate) {
    const Project project = tiny();
    const fs::path path = folder / "tiny.gif";
    const auto files = render::exportAnimation(project, render::AnimationFormat::Gif, path,
                                               project.exportSampling, options());
    ASSERT_EQ(files, std::vector<fs::path>{path});
    int error = 0;
    GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
    ASSERT_NE(gif, nullptr) << GifErrorString(error);
    ASSERT_EQ(DGifSlurp(gif), GIF_OK);
    EXPECT_EQ(gif->ImageCount, project.motion.frameCount);
    EXPECT_EQ(gif->SWidth, 160);
    EXPECT_EQ(gif->SHeight, 120);
    GraphicsControlBlock control;
    ASSERT_EQ(DGifSavedExtensionToGCB(gif, 2, &control), GIF_OK);
    EXPECT_EQ(control.DelayTime, 10);  // 1/10 s at 10 fps
    // The frames differ: the paper folds.
    const SavedImage& first = gif->SavedImages[0];
    const SavedImage& last = gif->SavedImages[gif->ImageCount - 1];
    EXPECT_NE(std::memcmp(first.RasterBits, last.RasterBits, 160 * 120), 0);
    DGifCloseFile(gif, &error);
    EXPECT_EQ(fs::status(path).permissions() & fs::perms::others_read, fs::perms::others_read);
}

TEST_F(AnimationExport, VideoHasOneDecodedPictureAtItsSizePerFrame) {
    const Project project = tiny();
    for (const char* name : {"tiny.mp4", "tiny.webm"}) {
        const fs::path path = folder / name;
        render::exportAnimation(project, render::animationFormatFor(path), path,
                                project.exportSampling, options());
        AVFormatContext* format = nullptr;
        ASSERT_EQ(avformat_open_input(&format, path.c_str(), nullptr, nullptr), 0) << name;
        ASSERT_GE(avformat_find_stream_info(format, nullptr), 0);
        const int stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
        ASSERT_GE(stream, 0);
        const AVCodecParameters* parameters = format->streams[stream]->codecpar;
        EXPECT_EQ(parameters->width, 160);
        EXPECT_EQ(parameters->height, 120);
        const AVCodec* codec = avcodec_find_decoder(parameters->codec_id);
        ASSERT_NE(codec, nullptr);
        AVCodecContext* decoder = avcodec_alloc_context3(codec);
        avcodec_parameters_to_context(decoder, parameters);
        ASSERT_EQ(avcodec_open2(decoder, codec, nullptr), 0);
        AVPacket* packet = av_packet_alloc();
        AVFrame* frame = av_frame_alloc();
        int pictures = 0;
        auto drain = [&] {
            while (avcodec_receive_frame(decoder, frame) == 0) {
                ++pictures;
            }
        };
        while (av_read_frame(format, packet) >= 0) {
            if (packet->stream_index == stream) {
                avcodec_send_packet(decoder, packet);
                drain();
            }
            av_packet_unref(packet);
        }
        avcodec_send_packet(decoder, nullptr);
        drain();
        EXPECT_EQ(pictures, project.motion.frameCount) << name;
        av_frame_free(&frame);
        av_packet_free(&packet);
        avcodec_free_context(&decoder);
        avformat_close_input(&format);
    }
    EXPECT_THROW(render::exportAnimation(project, render::AnimationFormat::Video,
                                         folder / "odd.mp4", project.exportSampling,
                                         [] {
                                             auto o = options();
                                             o.width = 161;
                                             return o;
                                         }()),
                 InvalidInputError);
    EXPECT_FALSE(fs::exists(folder / "odd.mp4"));
}

TEST_F(AnimationExport, PngSequenceIsNumberedByFrame) {
    const Project project = tiny();
    auto o = options();
    o.frames = {0, 2, 4};
    const auto files = render::exportAnimation(project, render::AnimationFormat::PngSequence,
                                               folder / "seq.png", project.exportSampling, o);
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[1].filename(), "seq-0002.png");
    for (const fs::path& file : files) {
        EXPECT_GT(fs::file_size(file), 100u);
    }
}

TEST_F(AnimationExport, CancelledWritesNothing) {
    const Project project = tiny();
    std::atomic<bool> cancel{false};
    auto o = options();
    o.cancel = &cancel;
    o.progress = [&](int done, int total) {
        if (done >= total / 2 + 1) {
            cancel = true;  // during the rendering
        }
    };
    const fs::path path = folder / "cancelled.gif";
    EXPECT_THROW(render::exportAnimation(project, render::AnimationFormat::Gif, path,
                                         project.exportSampling, o),
                 CancelledError);
    EXPECT_FALSE(fs::exists(path));
    for (const auto& entry : fs::directory_iterator(folder)) {
        EXPECT_EQ(entry.path().string().find("cancelled.gif.part"), std::string::npos);
    }
}

TEST_F(AnimationExport, RenderedFramesShowThePaper) {
    const Project project = tiny();
    render::OffscreenRenderer renderer(200, 150);
    MotionEvaluator evaluator;
    MotionEvaluationOptions evaluation;
    evaluation.sampling = project.exportSampling;
    evaluator.evaluate(project, evaluation);
    const FrameResult& closed = evaluator.frames()[4];
    renderer.scene().show(CreasePattern(project.pattern, 8), closed.evaluation.shape, closed.pose,
                          render::frameDiagnostics(closed, false));
    renderer.frameCamera(render::motionBounds({closed}, 6), render::defaultViewDirection(),
                         Eigen::Vector3d::UnitZ());
    const render::Image image = renderer.render();
    ASSERT_EQ(image.rgb.size(), 200u * 150u * 3u);
    // Some pixels are lit paper (warm: red > blue), the corners are background (grey-blue).
    int paper = 0;
    for (std::size_t k = 0; k < image.rgb.size(); k += 3) {
        paper += image.rgb[k] > image.rgb[k + 2] + 30;
    }
    EXPECT_GT(paper, 200 * 150 / 50);
    EXPECT_LT(image.rgb[0], image.rgb[2]);
}

}  // namespace
}  // namespace rotafold
