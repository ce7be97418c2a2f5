#pragma once
// The commands that change one value of the project: the old and the new value swap on undo and
// redo. A drag merges into one command while its gesture lasts (the same value, the same
// gesture), and a drag that ends where it started makes its command obsolete (Qt's undo framework
// then drops it). Each edit kind is a named subclass (key_frame_commands.h, pattern_commands.h,
// motion_commands.h) that says which value it changes.

#include <QUndoCommand>
#include <utility>

#include "rotafold/model/document.h"

namespace rotafold::model {

// Every command id in one place (QUndoCommand::id() merges commands with equal ids).
enum class CommandId : int {
    FoldAngle = 1,
    Torsion,
    Pose,
    SegmentCount,
    BoundaryCurvature,
    CreaseCurvature,
    Interpolation,
    OptimisePose,
    FrameCount,
    MoveKeyFrame,
    RenameKeyFrame,
    AddKeyFrame,
    RemoveKeyFrame,
    EditSampling,
    PaperThickness,
    Shape,   // every fold angle and torsion of a key frame at once (shape optimisation)
    Design,  // a key frame's fold with its ruling design (MATH.md §1.9)
    RulingControlPoints,  // the project's number of ruling control points
    Pattern,              // the whole crease pattern at once (Make It Fold)
};

// What the commands may touch in the document.
class DocumentEditor {
public:
    using Change = Document::Change;
    static Project& project(Document& document) { return document.m_project; }
    static void changed(Document& document, Change change, int keyIndex) {
        document.changed(change, keyIndex);
    }
};

// Which value of its kind a command changes: two commands of a drag merge only when they change
// the same one.
struct ValueKey {
    int keyIndex = -1;  // the key frame, −1 for a value of the pattern or the motion
    int point = -1;     // the control point, −1 for a value without one
    bool operator==(const ValueKey&) const = default;
};

template <class T>
class SetValueCommand : public QUndoCommand {
public:
    using Change = DocumentEditor::Change;

    // The value the command puts into the project.
    const T& newValue() const { return m_value; }
    // The slot of `project` the command changes.
    virtual T& valueIn(Project& project) const = 0;

    void redo() override { swap(); }
    void undo() override { swap(); }
    int id() const override { return static_cast<int>(m_id); }

    bool mergeWith(const QUndoCommand* other) override {
        const auto* next = dynamic_cast<const SetValueCommand*>(other);
        if (next == nullptr || m_gesture == 0 || next->m_gesture != m_gesture ||
            !(next->m_key == m_key)) {
            return false;
        }
        // The project already holds the newest value; this command keeps the oldest.
        setObsolete(m_value == valueIn(DocumentEditor::project(m_document)));
        return true;
    }

protected:
    // `gesture`: the drag the edit belongs to (0 outside one); `change` what observers hear.
    SetValueCommand(Document& document, CommandId id, ValueKey key, int gesture, Change change,
                    T value, const QString& text)
        : QUndoCommand(text),
          m_document(document),
          m_id(id),
          m_key(key),
          m_gesture(gesture),
          m_change(change),
          m_value(std::move(value)) {}

private:
    void swap() {
        using std::swap;
        swap(valueIn(DocumentEditor::project(m_document)), m_value);
        DocumentEditor::changed(m_document, m_change, m_key.keyIndex);
    }

    Document& m_document;
    CommandId m_id;
    ValueKey m_key;
    int m_gesture;
    Change m_change;
    T m_value;  // the value the next undo/redo puts into the project
};

}  // namespace rotafold::model
