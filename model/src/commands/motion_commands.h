#pragma once
// The edits of the motion's settings: interpolation, the pose of the in-between frames, the
// paper's thickness, the number of frames.

#include "commands/set_value_command.h"

namespace rotafold::model {

class InterpolationCommand final : public SetValueCommand<Interpolation> {
public:
    InterpolationCommand(Document& document, Interpolation interpolation, const QString& text)
        : SetValueCommand(document, CommandId::Interpolation, {}, 0, Change::Motion, interpolation,
                          text) {}
    Interpolation& valueIn(Project& project) const override { return project.motion.interpolation; }
};

class OptimisePoseEveryFrameCommand final : public SetValueCommand<bool> {
public:
    OptimisePoseEveryFrameCommand(Document& document, bool enabled, const QString& text)
        : SetValueCommand(document, CommandId::OptimisePose, {}, 0, Change::Motion, enabled, text) {
    }
    bool& valueIn(Project& project) const override { return project.motion.optimisePoseEveryFrame; }
};

class PaperThicknessCommand final : public SetValueCommand<double> {
public:
    PaperThicknessCommand(Document& document, double millimetres, const QString& text)
        : SetValueCommand(document, CommandId::PaperThickness, {}, 0, Change::Motion, millimetres,
                          text) {}
    double& valueIn(Project& project) const override { return project.motion.paperThickness; }
};

// How many ruling control points the rulings mode shows (MATH.md §1.9).
class RulingControlPointsCommand final : public SetValueCommand<int> {
public:
    RulingControlPointsCommand(Document& document, int count, const QString& text)
        : SetValueCommand(document, CommandId::RulingControlPoints, {}, 0, Change::Motion, count,
                          text) {}
    int& valueIn(Project& project) const override { return project.rulingControlPoints; }
};

class FrameCountCommand final : public SetValueCommand<int> {
public:
    FrameCountCommand(Document& document, int frames, int gesture, const QString& text)
        : SetValueCommand(document, CommandId::FrameCount, {}, gesture, Change::Motion, frames,
                          text) {}
    int& valueIn(Project& project) const override { return project.motion.frameCount; }
};

}  // namespace rotafold::model
