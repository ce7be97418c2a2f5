#include "cli/common.h"

#include <QGuiApplication>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "rotafold/error.h"
#include "rotafold/file_extension.h"
#include "rotafold/fold_format.h"
#include "rotafold/project_file.h"

namespace rotafold::cli {

bool isFoldFile(const std::string& path) {
    return lowerCaseExtension(path) == ".fold";
}

Project loadProject(const std::string& path) {
    return isFoldFile(path) ? readFoldFile(path) : readProjectFile(path);
}

std::string projectTarget(const Arguments& arguments) {
    const auto output = arguments.text(Option::Output);
    if (!output && isFoldFile(arguments.file())) {
        throw UsageError("'" + arguments.file() +
                         "' is a FOLD export: give -o OUT.rfold to write the project");
    }
    return output.value_or(arguments.file());
}

int findFrame(const Project& project, const std::string& which) {
    for (const KeyFrame& key : project.keyFrames) {
        if (key.name == which) {
            return key.frame;
        }
    }
    try {
        std::size_t used = 0;
        const int frame = std::stoi(which, &used);
        if (used == which.size() && frame >= 0 && frame < project.motion.frameCount) {
            return frame;
        }
    } catch (const std::exception&) {
    }
    throw InvalidInputError("there is no frame '" + which + "': give a frame from 0 to " +
                            std::to_string(project.motion.frameCount - 1) +
                            " or the name of a key frame");
}

int findKeyFrame(const Project& project, const std::string& which) {
    const int frame = findFrame(project, which);
    const int index = project.keyFrameAt(frame);
    if (index < 0) {
        throw InvalidInputError("frame " + std::to_string(frame) +
                                " is not a key frame (make it one with add-keyframe)");
    }
    return index;
}

std::vector<int> selectedKeyFrames(const Project& project, const Arguments& arguments) {
    if (const auto frame = arguments.text(Option::Frame)) {
        return {findKeyFrame(project, *frame)};
    }
    std::vector<int> all(project.keyFrames.size());
    for (std::size_t k = 0; k < all.size(); ++k) {
        all[k] = static_cast<int>(k);
    }
    return all;
}

std::vector<int> selectedFrames(const Project& project, const Arguments& arguments) {
    if (const auto frame = arguments.text(Option::Frame)) {
        return {findFrame(project, *frame)};
    }
    std::vector<int> frames;
    if (arguments.text(Option::Frames).value_or("all") == "keys") {
        for (const KeyFrame& key : project.keyFrames) {
            frames.push_back(key.frame);
        }
        return frames;
    }
    for (int f = 0; f < project.motion.frameCount; ++f) {
        frames.push_back(f);
    }
    return frames;
}

Sampling samplingFor(const Project& project, const Arguments& arguments) {
    Sampling sampling = project.exportSampling;
    if (const auto samples = arguments.count(Option::Samples)) {
        sampling.creaseSamples = *samples;
    }
    if (const auto gapSamples = arguments.count(Option::GapSamples)) {
        sampling.gapSamples = *gapSamples;
    }
    sampling.validate();
    return sampling;
}

int keyNameWidth(const Project& project) {
    std::size_t width = 10;
    for (const KeyFrame& key : project.keyFrames) {
        width = std::max(width, key.name.size() + 1);
    }
    return static_cast<int>(width);
}

std::pair<double, double> parseSize(const std::string& text, const std::string& option) {
    const std::size_t x = text.find('x');
    if (x != std::string::npos) {
        try {
            return {parseLength(text.substr(0, x), option),
                    parseLength(text.substr(x + 1), option)};
        } catch (const UsageError&) {
        }
    }
    throw UsageError(option + " needs WIDTHxHEIGHT, e.g. 160x90 (got '" + text + "')");
}

std::unique_ptr<QGuiApplication> guiApplication() {
    if (QGuiApplication::instance()) {
        return nullptr;
    }
    if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") &&
        qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
    }
    // Qt's note that it picked a runtime folder is noise on a command line.
    static const QtMessageHandler previous = qInstallMessageHandler(
        [](QtMsgType type, const QMessageLogContext& context, const QString& message) {
            if (message.startsWith(QLatin1String("QStandardPaths:"))) {
                return;
            }
            if (previous) {
                previous(type, context, message);
            } else {
                std::cerr << message.toStdString() << '\n';
            }
        });
    static int argc = 1;
    static char name[] = "rotafold-cli";
    static char* argv[] = {name, nullptr};
    return std::make_unique<QGuiApplication>(argc, argv);
}

}  // namespace rotafold::cli
