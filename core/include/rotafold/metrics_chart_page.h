#pragma once
// The metrics chart as a vector page (vector_page.h), for SVG and PNG export: the mean and the
// largest gap of every frame (left axis) and the largest quad flatness (right axis), the key
// frames marked, as the workbench's metrics pane shows them.

#include <vector>

#include "rotafold/motion.h"
#include "rotafold/project.h"
#include "rotafold/vector_page.h"

namespace rotafold {

// Frames not evaluated (a cancelled run) are gaps in the curves. Throws InvalidInputError when
// `frames` does not belong to the project or the page is smaller than 60 × 40 mm.
VectorPage metricsChartPage(const Project& project, const std::vector<FrameResult>& frames,
                            double widthMm = 160.0, double heightMm = 90.0);

}  // namespace rotafold
