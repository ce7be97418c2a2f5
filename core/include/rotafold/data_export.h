#pragma once
// The measurements as tables (CSV, RFC 4180: comma-separated, a header row, '.' decimals, text
// quoted when it needs to be), for spreadsheets, plotting scripts and reports.

#include <string>
#include <vector>

#include "rotafold/motion.h"
#include "rotafold/project.h"

namespace rotafold {

// One row per frame of an evaluated motion: frame, time, key frame, how its pose was found, the
// paper's gap (mean, max), the material gap (mean, max), quad flatness, angle-sum and isometry
// errors, ruling crossings, validity, colliding face pairs and the deepest penetration. Frames
// not evaluated (a cancelled run) are left out. Throws InvalidInputError when `frames` does not
// belong to the project (a different frame count).
std::string metricsCsv(const Project& project, const std::vector<FrameResult>& frames);

// One row per control point of each profile per frame (long format: the fold angle and the
// torsion have their own control points): frame, time, key frame, parameter ("fold_angle_deg" or
// "torsion_per_mm"), control point, its arc length along the crease, value. `creaseLength` [mm]
// places the control points (CreasePattern::creaseLength()).
std::string parametersCsv(const Project& project, const std::vector<FrameResult>& frames,
                          double creaseLength);

// RFC 4180 field: quoted when it holds a comma, a quote or a line break (quotes doubled).
std::string csvField(const std::string& text);

}  // namespace rotafold
