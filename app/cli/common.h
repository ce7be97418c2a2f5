#pragma once
// What the rotafold-cli commands share: reading the project, finding frames, the sampling.

#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "rotafold/project.h"
#include "rotafold/sampling.h"

class QGuiApplication;

namespace rotafold::cli {

// A project file, or the FOLD file Rotafold exported from one (its project is imported).
Project loadProject(const std::string& path);
bool isFoldFile(const std::string& path);

// Where a command that changes the project writes it: OUT, or FILE itself unless FILE is a FOLD
// export (a project file must not overwrite it).
std::string projectTarget(const Arguments& arguments);

// A frame of the motion by number, or a key frame's by its name.
int findFrame(const Project& project, const std::string& which);
// The key frame at frame K (number or name); an interpolated frame is an error.
int findKeyFrame(const Project& project, const std::string& which);
// --frame K's key frame, or every key frame.
std::vector<int> selectedKeyFrames(const Project& project, const Arguments& arguments);
// --frame K, --frames all|keys (default all).
std::vector<int> selectedFrames(const Project& project, const Arguments& arguments);

// The project's export sampling with --samples and --gap-samples applied.
Sampling samplingFor(const Project& project, const Arguments& arguments);

// The key-frame name column of the tables: wide enough for the longest name.
int keyNameWidth(const Project& project);

// Two numbers "WxH" (sizes of a chart in mm, of an animation in pixels).
std::pair<double, double> parseSize(const std::string& text, const std::string& option);

// QPainter needs a QGuiApplication (fonts); without a display it runs on Qt's offscreen
// platform. Returns the application it created (none when one exists); it must outlive the
// painting, and is destroyed with the returned pointer so that Qt and fontconfig release what
// they hold.
std::unique_ptr<QGuiApplication> guiApplication();

// The commands, one file each.
int info(const Arguments& arguments, std::ostream& out);
int evaluate(const Arguments& arguments, std::ostream& out);
int optimizePose(const Arguments& arguments, std::ostream& out);
int optimizeMotion(const Arguments& arguments, std::ostream& out);
int addKeyFrame(const Arguments& arguments, std::ostream& out);
int exportCommand(const Arguments& arguments, std::ostream& out);
int rulings(const Arguments& arguments, std::ostream& out);
int setRulings(const Arguments& arguments, std::ostream& out);
int importPrototype(const Arguments& arguments, std::ostream& out);
int repair(const Arguments& arguments, std::ostream& out);

}  // namespace rotafold::cli
