// rotafold-cli add-keyframe FILE --frame K: an interpolated frame becomes a key frame.
#include <ostream>

#include "cli/common.h"
#include "rotafold/motion.h"
#include "rotafold/project_file.h"

namespace rotafold::cli {

int addKeyFrame(const Arguments& arguments, std::ostream& out) {
    if (!arguments.text(Option::Frame)) {
        throw UsageError("add-keyframe needs the frame: --frame K");
    }
    Project project = loadProject(arguments.file());
    const int frame = findFrame(project, *arguments.text(Option::Frame));
    // The editing sampling, as the GUI's "add current frame as key frame".
    const KeyFrame key = keyFrameFromFrame(project, frame, project.editSampling);
    const int index = project.keyFrameInsertionIndex(frame);
    project.keyFrames.insert(project.keyFrames.begin() + index, key);
    const std::string target = projectTarget(arguments);
    writeProjectFile(target, project);
    out << "frame " << frame << " is now key frame " << index << " ('" << key.name << "'); wrote "
        << target << '\n';
    return kOk;
}

}  // namespace rotafold::cli
