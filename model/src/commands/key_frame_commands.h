#pragma once
// The edits of one key frame: a control value of its fold or torsion, its pose, its whole shape,
// its frame and name; and adding or removing a key frame.

#include <string>
#include <vector>

#include "commands/set_value_command.h"

namespace rotafold::model {

// One control value of a key frame's fold-angle or torsion profile.
class ProfileValueCommand : public SetValueCommand<double> {
public:
    using Profile = std::vector<double> FoldParameters::*;

    ProfileValueCommand(Document& document, CommandId id, Profile profile, int keyIndex, int point,
                        double value, int gesture, const QString& text)
        : SetValueCommand(document, id, {keyIndex, point}, gesture, Change::KeyFrame, value, text),
          m_profile(profile),
          m_keyIndex(keyIndex),
          m_point(point) {}

    double& valueIn(Project& project) const override {
        return (project.keyFrames[m_keyIndex].fold.*m_profile)[m_point];
    }

private:
    Profile m_profile;
    int m_keyIndex, m_point;
};

class FoldAngleCommand final : public ProfileValueCommand {
public:
    FoldAngleCommand(Document& document, int keyIndex, int point, double radians, int gesture,
                     const QString& text)
        : ProfileValueCommand(document, CommandId::FoldAngle, &FoldParameters::foldAngle, keyIndex,
                              point, radians, gesture, text) {}
};

class TorsionCommand final : public ProfileValueCommand {
public:
    TorsionCommand(Document& document, int keyIndex, int point, double perMillimetre, int gesture,
                   const QString& text)
        : ProfileValueCommand(document, CommandId::Torsion, &FoldParameters::torsion, keyIndex,
                              point, perMillimetre, gesture, text) {}
};

class PoseCommand final : public SetValueCommand<SegmentPose> {
public:
    PoseCommand(Document& document, int keyIndex, SegmentPose pose, int gesture,
                const QString& text)
        : SetValueCommand(document, CommandId::Pose, {keyIndex, -1}, gesture, Change::KeyFrame,
                          std::move(pose), text),
          m_keyIndex(keyIndex) {}
    SegmentPose& valueIn(Project& project) const override {
        return project.keyFrames[m_keyIndex].pose;
    }

private:
    int m_keyIndex;
};

// Every fold angle and torsion of a key frame at once (the profiles' lengths may change).
class KeyFrameShapeCommand final : public SetValueCommand<FoldParameters> {
public:
    KeyFrameShapeCommand(Document& document, int keyIndex, FoldParameters fold, int gesture,
                         const QString& text)
        : SetValueCommand(document, CommandId::Shape, {keyIndex, -1}, gesture, Change::KeyFrame,
                          std::move(fold), text),
          m_keyIndex(keyIndex) {}
    FoldParameters& valueIn(Project& project) const override {
        return project.keyFrames[m_keyIndex].fold;
    }

private:
    int m_keyIndex;
};

// A key frame's fold together with its ruling design (set, changed or dropped): the edits of the
// rulings mode, and the fold edits of a key frame designed by its rulings, which keep that form.
// Its frame, name and pose are what the command found; other commands do not interleave with it.
class KeyFrameDesignCommand final : public SetValueCommand<KeyFrame> {
public:
    KeyFrameDesignCommand(Document& document, int keyIndex, KeyFrame key, int gesture,
                          const QString& text)
        : SetValueCommand(document, CommandId::Design, {keyIndex, -1}, gesture, Change::KeyFrame,
                          std::move(key), text),
          m_keyIndex(keyIndex) {}
    KeyFrame& valueIn(Project& project) const override { return project.keyFrames[m_keyIndex]; }

private:
    int m_keyIndex;
};

class MoveKeyFrameCommand final : public SetValueCommand<int> {
public:
    MoveKeyFrameCommand(Document& document, int keyIndex, int frame, int gesture,
                        const QString& text)
        : SetValueCommand(document, CommandId::MoveKeyFrame, {keyIndex, -1}, gesture,
                          Change::KeyFrame, frame, text),
          m_keyIndex(keyIndex) {}
    int& valueIn(Project& project) const override { return project.keyFrames[m_keyIndex].frame; }

private:
    int m_keyIndex;
};

class RenameKeyFrameCommand final : public SetValueCommand<std::string> {
public:
    RenameKeyFrameCommand(Document& document, int keyIndex, std::string name, const QString& text)
        : SetValueCommand(document, CommandId::RenameKeyFrame, {keyIndex, -1}, 0, Change::KeyFrame,
                          std::move(name), text),
          m_keyIndex(keyIndex) {}
    std::string& valueIn(Project& project) const override {
        return project.keyFrames[m_keyIndex].name;
    }

private:
    int m_keyIndex;
};

// Inserts a key frame (redo) and takes it out again (undo); the remove command is the reverse.
class KeyFrameListCommand : public QUndoCommand {
protected:
    KeyFrameListCommand(Document& document, int keyIndex, KeyFrame key, bool insert,
                        const QString& text)
        : QUndoCommand(text),
          m_document(document),
          m_index(keyIndex),
          m_key(std::move(key)),
          m_insert(insert) {}

public:
    void redo() override { apply(m_insert); }
    void undo() override { apply(!m_insert); }
    int id() const override {
        return static_cast<int>(m_insert ? CommandId::AddKeyFrame : CommandId::RemoveKeyFrame);
    }

private:
    void apply(bool insert) {
        auto& keys = DocumentEditor::project(m_document).keyFrames;
        if (insert) {
            keys.insert(keys.begin() + m_index, m_key);
            DocumentEditor::changed(m_document, DocumentEditor::Change::KeyFrameAdded, m_index);
        } else {
            m_key = std::move(keys[m_index]);
            keys.erase(keys.begin() + m_index);
            DocumentEditor::changed(m_document, DocumentEditor::Change::KeyFrameRemoved, m_index);
        }
    }

    Document& m_document;
    int m_index;
    KeyFrame m_key;
    bool m_insert;
};

class AddKeyFrameCommand final : public KeyFrameListCommand {
public:
    AddKeyFrameCommand(Document& document, int keyIndex, KeyFrame key, const QString& text)
        : KeyFrameListCommand(document, keyIndex, std::move(key), true, text) {}
};

class RemoveKeyFrameCommand final : public KeyFrameListCommand {
public:
    RemoveKeyFrameCommand(Document& document, int keyIndex, KeyFrame key, const QString& text)
        : KeyFrameListCommand(document, keyIndex, std::move(key), false, text) {}
};

}  // namespace rotafold::model
