#pragma once
// A frame of the motion designed by its rulings (MATH.md §1.9): what `rotafold-cli set-rulings`
// and the crease editor's rulings mode do to a project, in one place.

#include <optional>

#include "rotafold/metrics.h"
#include "rotafold/project.h"
#include "rotafold/ruling_design.h"
#include "rotafold/sampling.h"
#include "rotafold/segment_builder.h"

namespace rotafold {

// The fold of frame `frame` (a key frame's, or what the motion interpolates there) and the
// direction its flat-state rulings are the limit of (MATH.md §2.3).
struct FrameFold {
    FoldParameters fold;
    std::optional<FoldParameters> flatLimitDirection;
};
FrameFold frameFold(const Project& project, int frame);

// The rulings a frame shows at `count` ruling control points (rulingsOfFold of its fold).
RulingParameters frameRulings(const Project& project, int frame, int count);

struct RulingEdit {
    KeyFrame key;           // the key frame designed by the rulings (its `rulings` set)
    int index = 0;          // its index in the project's key frames
    bool inserted = false;  // an interpolated frame became this key frame
    RulingFit fit;
    SegmentMetrics metrics;  // of the new shape, at the checking sampling
};

// Frame `frame` designed by `design` (its fold angle at the start is taken from the frame: the
// rulings do not determine it). An interpolated frame becomes a key frame with its interpolated
// shape and evaluated pose (as keyFrameFromFrame), designed in the same step. Refuses, with
// GeometryError naming the reason and nothing changed, a flat frame, rulings that need a fold of
// 180° or more, an emphasised handle the fold cannot reach, and rulings that cross inside the
// paper (or run tangent to the crease) at `checkSampling` where the frame's present ones do not.
// With an emphasised handle (a drag) the stored design is the rulings the new fold shows: the
// handle where it was turned, the others where the fold took them.
RulingEdit designFrameByRulings(const Project& project, int frame, RulingParameters design,
                                const Sampling& checkSampling,
                                const RulingFitOptions& options = {});
// The same with the builder of the check sampling given, whose pattern must be the one the
// overload above makes, CreasePattern(project.pattern) (the default curve segments): a drag
// passes the document's edit builder (making the pattern again, its crease length root-found, was
// a fifth of a ruling-drag event's own work). Throws InvalidInputError for another builder.
RulingEdit designFrameByRulings(const Project& project, int frame, RulingParameters design,
                                const SegmentBuilder& checkBuilder,
                                const RulingFitOptions& options = {});

// `edit` applied: the key frame replaced or inserted.
void applyRulingEdit(Project& project, const RulingEdit& edit);

}  // namespace rotafold
