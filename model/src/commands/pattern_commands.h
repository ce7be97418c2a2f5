#pragma once
// The edits of the crease pattern (every frame changes with them) and of its editing sampling.

#include "commands/set_value_command.h"

namespace rotafold::model {

class SegmentCountCommand final : public SetValueCommand<int> {
public:
    SegmentCountCommand(Document& document, int segments, int gesture, const QString& text)
        : SetValueCommand(document, CommandId::SegmentCount, {}, gesture, Change::Pattern, segments,
                          text) {}
    int& valueIn(Project& project) const override { return project.pattern.segmentCount; }
};

class BoundaryCurvatureCommand final : public SetValueCommand<double> {
public:
    BoundaryCurvatureCommand(Document& document, double perMillimetre, int gesture,
                             const QString& text)
        : SetValueCommand(document, CommandId::BoundaryCurvature, {}, gesture, Change::Pattern,
                          perMillimetre, text) {}
    double& valueIn(Project& project) const override { return project.pattern.boundaryCurvature; }
};

class CreaseCurvatureCommand final : public SetValueCommand<double> {
public:
    CreaseCurvatureCommand(Document& document, int point, double perMillimetre, int gesture,
                           const QString& text)
        : SetValueCommand(document, CommandId::CreaseCurvature, {-1, point}, gesture,
                          Change::Pattern, perMillimetre, text),
          m_point(point) {}
    double& valueIn(Project& project) const override {
        return project.pattern.creaseCurvature[m_point];
    }

private:
    int m_point;
};

// The whole crease pattern at once: a repaired design (Motion ▸ Make It Fold…) changes several
// of its values together.
class PatternCommand final : public SetValueCommand<CreasePatternSpec> {
public:
    PatternCommand(Document& document, CreasePatternSpec spec, const QString& text)
        : SetValueCommand(document, CommandId::Pattern, {}, 0, Change::Pattern, std::move(spec),
                          text) {}
    CreasePatternSpec& valueIn(Project& project) const override { return project.pattern; }
};

// The crease samples n of every interactive frame.
class EditSamplingCommand final : public SetValueCommand<int> {
public:
    EditSamplingCommand(Document& document, int samples, const QString& text)
        : SetValueCommand(document, CommandId::EditSampling, {}, 0, Change::Pattern, samples,
                          text) {}
    int& valueIn(Project& project) const override { return project.editSampling.creaseSamples; }
};

}  // namespace rotafold::model
