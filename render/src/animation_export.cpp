#include "rotafold/render/animation_export.h"

#include <gif_lib.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstring>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "rotafold/atomic_file.h"
#include "rotafold/error.h"
#include "rotafold/file_extension.h"
#include "rotafold/mesh_export.h"

namespace rotafold::render {

namespace fs = std::filesystem;

AnimationFormat animationFormatFor(const fs::path& path) {
    const std::string extension = lowerCaseExtension(path);
    if (extension == ".png") {
        return AnimationFormat::PngSequence;
    }
    if (extension == ".gif") {
        return AnimationFormat::Gif;
    }
    if (extension == ".mp4" || extension == ".mkv" || extension == ".webm" || extension == ".ogv") {
        return AnimationFormat::Video;
    }
    throw InvalidInputError("cannot tell the animation format from '" + path.string() +
                            "': use .png (a sequence), .gif, or a video: .mp4, .mkv, .webm, .ogv");
}

// === Encoders ================================================================================

struct AnimationWriter::Encoder {
    virtual ~Encoder() = default;
    virtual void add(const Image& image) = 0;
    virtual std::vector<fs::path> finish() = 0;
};

namespace {

// A temporary next to the target, renamed over it when the encoder finishes; removed otherwise.
struct TemporaryFile {
    fs::path target, temporary;
    explicit TemporaryFile(const fs::path& path) : target(path) {
        temporary = path;
        temporary += ".part-" + std::to_string(::getpid());
    }
    ~TemporaryFile() {
        std::error_code ignored;
        fs::remove(temporary, ignored);
    }
    fs::path commit() {
        // giflib creates its file for the owner only; a new file gets the usual 0666 & ~umask.
        const mode_t mask = ::umask(0);
        ::umask(mask);
        ::chmod(temporary.c_str(), 0666 & ~mask);
        std::error_code error;
        fs::rename(temporary, target, error);
        if (error) {
            throw Error("cannot write " + target.string() + ": " + error.message());
        }
        return target;
    }
};

class PngSequenceEncoder : public AnimationWriter::Encoder {
public:
    PngSequenceEncoder(const fs::path& path, std::vector<int> frames, int frameCount)
        : m_paths(seriesPaths(path, frames, frameCount)) {}
    void add(const Image& image) override {
        if (m_files.size() >= m_paths.size()) {
            throw Error("more frames than the PNG sequence was opened for");
        }
        vtkNew<vtkImageData> data;
        data->SetDimensions(image.width, image.height, 1);
        data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
        auto* pixels = static_cast<unsigned char*>(data->GetScalarPointer());
        const std::size_t row = static_cast<std::size_t>(image.width) * 3;
        for (int y = 0; y < image.height; ++y) {  // VTK's rows run from the bottom
            std::memcpy(pixels + row * y, image.rgb.data() + row * (image.height - 1 - y), row);
        }
        vtkNew<vtkPNGWriter> writer;
        writer->SetInputData(data);
        writer->WriteToMemoryOn();
        writer->Write();
        vtkUnsignedCharArray* bytes = writer->GetResult();
        m_files.emplace_back(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                             static_cast<std::size_t>(bytes->GetNumberOfValues()));
    }
    std::vector<fs::path> finish() override {
        if (m_files.size() != m_paths.size()) {
            throw Error("the PNG sequence is missing frames");
        }
        for (std::size_t k = 0; k < m_files.size(); ++k) {
            writeFileAtomically(m_paths[k], m_files[k]);
        }
        return m_paths;
    }

private:
    std::vector<fs::path> m_paths;
    std::vector<std::string> m_files;  // written together at the end: no partial sequence
};

class GifEncoder : public AnimationWriter::Encoder {
public:
    GifEncoder(const fs::path& path, int width, int height, double fps, bool loop)
        : m_file(path), m_width(width), m_height(height) {
        // GIF delays are in hundredths of a second.
        m_delay = static_cast<int>(std::clamp(std::lround(100.0 / fps), 1L, 65535L));
        int error = 0;
        m_gif = EGifOpenFileName(m_file.temporary.c_str(), false, &error);
        if (!m_gif) {
            throw Error("cannot write " + path.string() + ": " + GifErrorString(error));
        }
        EGifSetGifVersion(m_gif, true);
        check(EGifPutScreenDesc(m_gif, width, height, 8, 0, nullptr));
        if (loop) {
            // The NETSCAPE2.0 extension: repeat forever.
            const unsigned char application[] = "NETSCAPE2.0";
            const unsigned char repeat[] = {1, 0, 0};
            check(EGifPutExtensionLeader(m_gif, APPLICATION_EXT_FUNC_CODE));
            check(EGifPutExtensionBlock(m_gif, 11, application));
            check(EGifPutExtensionBlock(m_gif, 3, repeat));
            check(EGifPutExtensionTrailer(m_gif));
        }
    }
    ~GifEncoder() override {
        if (m_gif) {
            int error = 0;
            EGifCloseFile(m_gif, &error);
        }
    }
    void add(const Image& image) override {
        const std::size_t count = static_cast<std::size_t>(m_width) * m_height;
        std::vector<GifByteType> red(count), green(count), blue(count), indices(count);
        for (std::size_t k = 0; k < count; ++k) {
            red[k] = image.rgb[3 * k];
            green[k] = image.rgb[3 * k + 1];
            blue[k] = image.rgb[3 * k + 2];
        }
        // Median cut to this frame's own 256 colours (a local colour map per frame).
        int colours = 256;
        std::vector<GifColorType> palette(256);
        if (GifQuantizeBuffer(m_width, m_height, &colours, red.data(), green.data(), blue.data(),
                              indices.data(), palette.data()) == GIF_ERROR) {
            throw Error("the GIF encoder could not reduce a frame to 256 colours");
        }
        ColorMapObject* map = GifMakeMapObject(256, palette.data());
        GraphicsControlBlock control{};
        control.DisposalMode = DISPOSE_DO_NOT;
        control.DelayTime = m_delay;
        control.TransparentColor = NO_TRANSPARENT_COLOR;
        GifByteType extension[4];
        EGifGCBToExtension(&control, extension);
        const bool ok = EGifPutExtension(m_gif, GRAPHICS_EXT_FUNC_CODE, 4, extension) == GIF_OK &&
                        EGifPutImageDesc(m_gif, 0, 0, m_width, m_height, false, map) == GIF_OK;
        GifFreeMapObject(map);
        if (!ok) {
            fail();
        }
        for (int y = 0; y < m_height; ++y) {
            check(EGifPutLine(m_gif, indices.data() + static_cast<std::size_t>(y) * m_width,
                              m_width));
        }
    }
    std::vector<fs::path> finish() override {
        int error = 0;
        const int result = EGifCloseFile(m_gif, &error);
        m_gif = nullptr;
        if (result == GIF_ERROR) {
            throw Error("cannot finish " + m_file.target.string() + ": " + GifErrorString(error));
        }
        return {m_file.commit()};
    }

private:
    void check(int result) {
        if (result == GIF_ERROR) {
            fail();
        }
    }
    [[noreturn]] void fail() {
        throw Error("cannot write " + m_file.target.string() + ": " +
                    GifErrorString(m_gif ? m_gif->Error : 0));
    }
    TemporaryFile m_file;
    GifFileType* m_gif = nullptr;
    int m_width, m_height, m_delay = 4;
};

std::string averror(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

class VideoEncoder : public AnimationWriter::Encoder {
public:
    VideoEncoder(const fs::path& path, int width, int height, double fps) : m_file(path) {
        if (width % 2 != 0 || height % 2 != 0) {
            throw InvalidInputError("a video needs an even width and height (got " +
                                    std::to_string(width) + " × " + std::to_string(height) + ")");
        }
        m_width = width;
        m_height = height;
        av_log_set_level(AV_LOG_ERROR);  // x264's statistics are not for our users
        const std::string extension = path.extension().string();
        // The container from the target's extension (the temporary has none).
        const std::string shortName = extension == ".mkv"    ? "matroska"
                                      : extension == ".webm" ? "webm"
                                      : extension == ".ogv"  ? "ogg"
                                                             : "mp4";
        if (avformat_alloc_output_context2(&m_format, nullptr, shortName.c_str(),
                                           m_file.temporary.c_str()) < 0 ||
            !m_format) {
            throw Error("the video container " + extension + " is not available");
        }
        AVCodecID id = m_format->oformat->video_codec;
        if (shortName == "mp4" || shortName == "matroska") {
            id = AV_CODEC_ID_H264;
        } else if (shortName == "ogg") {
            id = AV_CODEC_ID_THEORA;
        }
        const AVCodec* codec = avcodec_find_encoder(id);
        if (!codec) {
            codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);  // without libx264
        }
        if (!codec) {
            throw Error("no video encoder for " + extension + " in this FFmpeg build");
        }
        m_stream = avformat_new_stream(m_format, nullptr);
        m_codec = avcodec_alloc_context3(codec);
        const AVRational rate = av_d2q(fps, 100000);
        m_codec->width = width;
        m_codec->height = height;
        m_codec->time_base = av_inv_q(rate);
        m_codec->framerate = rate;
        m_codec->pix_fmt = AV_PIX_FMT_YUV420P;
        m_codec->gop_size = 12;
        m_codec->bit_rate = static_cast<int64_t>(width) * height * 4;  // generous for line art
        if (codec->id == AV_CODEC_ID_H264) {
            av_opt_set(m_codec->priv_data, "preset", "medium", 0);
            av_opt_set(m_codec->priv_data, "crf", "20", 0);
        }
        if (m_format->oformat->flags & AVFMT_GLOBALHEADER) {
            m_codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        }
        int result = avcodec_open2(m_codec, codec, nullptr);
        if (result < 0) {
            throw Error("the video encoder " + std::string(codec->name) +
                        " could not start: " + averror(result));
        }
        avcodec_parameters_from_context(m_stream->codecpar, m_codec);
        m_stream->time_base = m_codec->time_base;
        m_stream->avg_frame_rate = rate;
        result = avio_open(&m_format->pb, m_file.temporary.c_str(), AVIO_FLAG_WRITE);
        if (result < 0) {
            throw Error("cannot write " + path.string() + ": " + averror(result));
        }
        result = avformat_write_header(m_format, nullptr);
        if (result < 0) {
            throw Error("cannot write the video header: " + averror(result));
        }
        m_scale = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                                 SWS_BICUBIC, nullptr, nullptr, nullptr);
        m_frame = av_frame_alloc();
        m_frame->format = AV_PIX_FMT_YUV420P;
        m_frame->width = width;
        m_frame->height = height;
        av_frame_get_buffer(m_frame, 0);
        m_packet = av_packet_alloc();
    }
    ~VideoEncoder() override {
        if (m_format && m_format->pb) {
            avio_closep(&m_format->pb);
        }
        av_packet_free(&m_packet);
        av_frame_free(&m_frame);
        sws_freeContext(m_scale);
        avcodec_free_context(&m_codec);
        avformat_free_context(m_format);
    }
    void add(const Image& image) override {
        av_frame_make_writable(m_frame);
        const uint8_t* source[1] = {image.rgb.data()};
        const int stride[1] = {3 * image.width};
        sws_scale(m_scale, source, stride, 0, image.height, m_frame->data, m_frame->linesize);
        m_frame->pts = m_next++;
        send(m_frame);
    }
    std::vector<fs::path> finish() override {
        send(nullptr);  // drain the encoder
        const int result = av_write_trailer(m_format);
        avio_closep(&m_format->pb);
        if (result < 0) {
            throw Error("cannot finish the video: " + averror(result));
        }
        return {m_file.commit()};
    }

private:
    void send(const AVFrame* frame) {
        int result = avcodec_send_frame(m_codec, frame);
        if (result < 0) {
            throw Error("video encoding failed: " + averror(result));
        }
        while ((result = avcodec_receive_packet(m_codec, m_packet)) >= 0) {
            av_packet_rescale_ts(m_packet, m_codec->time_base, m_stream->time_base);
            m_packet->stream_index = m_stream->index;
            result = av_interleaved_write_frame(m_format, m_packet);
            if (result < 0) {
                throw Error("cannot write the video: " + averror(result));
            }
        }
        if (result != AVERROR(EAGAIN) && result != AVERROR_EOF) {
            throw Error("video encoding failed: " + averror(result));
        }
    }
    TemporaryFile m_file;
    int m_width = 0, m_height = 0;
    AVFormatContext* m_format = nullptr;
    AVCodecContext* m_codec = nullptr;
    AVStream* m_stream = nullptr;
    SwsContext* m_scale = nullptr;
    AVFrame* m_frame = nullptr;
    AVPacket* m_packet = nullptr;
    int64_t m_next = 0;
};

}  // namespace

AnimationWriter::AnimationWriter(AnimationFormat format, const fs::path& path, int width,
                                 int height, double framesPerSecond, std::vector<int> frameNumbers,
                                 int frameCount, bool loop) {
    if (!(framesPerSecond >= 1.0 && framesPerSecond <= 120.0)) {
        throw InvalidInputError("the frame rate must be from 1 to 120 frames per second");
    }
    if (width < 16 || height < 16 || width > 8192 || height > 8192) {
        throw InvalidInputError("an animation frame must be 16 to 8192 pixels wide and high");
    }
    switch (format) {
        case AnimationFormat::PngSequence:
            m_encoder =
                std::make_unique<PngSequenceEncoder>(path, std::move(frameNumbers), frameCount);
            break;
        case AnimationFormat::Gif:
            m_encoder = std::make_unique<GifEncoder>(path, width, height, framesPerSecond, loop);
            break;
        case AnimationFormat::Video:
            m_encoder = std::make_unique<VideoEncoder>(path, width, height, framesPerSecond);
            break;
    }
}

AnimationWriter::~AnimationWriter() = default;

void AnimationWriter::add(const Image& image) {
    m_encoder->add(image);
}

std::vector<fs::path> AnimationWriter::finish() {
    return m_encoder->finish();
}

// === Rendering the motion ====================================================================

FrameDiagnostics frameDiagnostics(const FrameResult& frame, bool showGap) {
    FrameDiagnostics diagnostics;
    const FrameEvaluation& evaluation = frame.evaluation;
    diagnostics.crossings = evaluation.metrics.crossings;
    diagnostics.collidingFaces = evaluation.collisions.collidingFaces;
    diagnostics.gapArcLength = evaluation.gap.arcLength;
    diagnostics.gapDistance = evaluation.gap.distance;
    diagnostics.showGap = showGap;
    return diagnostics;
}

Eigen::AlignedBox3d motionBounds(const std::vector<FrameResult>& frames, int segmentCount) {
    Eigen::AlignedBox3d bounds;
    for (const FrameResult& frame : frames) {
        for (int k = 0; k < segmentCount; ++k) {
            const Eigen::Isometry3d transform = segmentCopyTransform(frame.pose, k, segmentCount);
            for (const Eigen::Vector3d& v : frame.evaluation.shape.vertices3d) {
                bounds.extend(transform * v);
            }
        }
    }
    return bounds;
}

std::vector<fs::path> writeAnimation(OffscreenRenderer& renderer, const Project& project,
                                     const std::vector<int>& frames,
                                     const std::vector<FrameResult>& results, const fs::path& path,
                                     const AnimationSettings& settings, const AnimationView& view,
                                     int curveSegments,
                                     const std::function<bool(int done, int total)>& progress) {
    if (frames.size() != results.size() || frames.empty()) {
        throw InvalidInputError("an animation needs its frames and their evaluations");
    }
    AnimationWriter writer(animationFormatFor(path), path, settings.width, settings.height,
                           settings.framesPerSecond, frames, project.motion.frameCount,
                           settings.loop);
    if (view.camera) {
        renderer.setCameraView(*view.camera);
    } else {
        renderer.frameCamera(motionBounds(results, project.pattern.segmentCount),
                             defaultViewDirection(), Eigen::Vector3d::UnitZ());
    }
    const CreasePattern pattern(project.pattern, curveSegments);
    const int total = static_cast<int>(results.size());
    for (int k = 0; k < total; ++k) {
        const FrameResult& frame = results[static_cast<std::size_t>(k)];
        renderer.scene().show(pattern, frame.evaluation.shape, frame.pose,
                              frameDiagnostics(frame, view.gapColours), view.display);
        writer.add(renderer.render());
        if (progress && !progress(k + 1, total)) {
            throw CancelledError();  // the writer removes what it began
        }
    }
    return writer.finish();
}

std::vector<fs::path> exportAnimation(const Project& project, AnimationFormat format,
                                      const fs::path& path, const Sampling& sampling,
                                      const AnimationOptions& options) {
    if (animationFormatFor(path) != format) {
        throw InvalidInputError("the animation format does not match '" + path.string() + "'");
    }
    ExportJob job;
    job.kind = ExportKind::Animation;
    job.path = path;
    job.frames = options.frames;
    job.sampling = sampling;
    job.animation = {options.width, options.height, options.framesPerSecond, options.loop};
    validate(job, project);
    OffscreenRenderer renderer(options.width, options.height);
    // Progress over both halves: the frames evaluated, then rendered.
    const int shown = static_cast<int>(options.frames.empty() ? project.motion.frameCount
                                                              : options.frames.size());
    const ExportResult evaluated = runExport(project, job, {}, options.cancel, [&](int done, int) {
        if (options.progress) {
            options.progress(done, 2 * shown);
        }
    });
    return writeAnimation(renderer, project, evaluated.animationFrames, evaluated.animationResults,
                          path, job.animation,
                          {options.camera, options.display, options.gapColours},
                          sampling.curveSegments, [&](int done, int) {
                              if (options.progress) {
                                  options.progress(shown + done, 2 * shown);
                              }
                              return !(options.cancel && options.cancel->load());
                          });
}

}  // namespace rotafold::render
