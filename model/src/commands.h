#pragma once
// The undo commands of the document (internal to the model). Value changes swap the old and the
// new value; a drag merges into one command while its gesture lasts, and a drag that ends where
// it started makes its command obsolete (Qt's undo framework then drops it).

#include <QUndoCommand>
#include <functional>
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
    Shape,  // every fold angle and torsion of a key frame at once (shape optimisation)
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

template <class T>
class SetValueCommand : public QUndoCommand {
public:
    using Access = std::function<T&(Project&)>;
    struct Target {
        CommandId id;
        int index;    // which value of its kind (key frame and control point, …)
        int gesture;  // 0 outside a drag
        DocumentEditor::Change change;
        int keyIndex;  // for keyFrameChanged, −1 otherwise
    };

    SetValueCommand(Document& document, const Target& target, T value, Access access,
                    const QString& text)
        : QUndoCommand(text),
          m_document(document),
          m_target(target),
          m_value(std::move(value)),
          m_access(std::move(access)) {}

    void redo() override { swap(); }
    void undo() override { swap(); }
    int id() const override { return static_cast<int>(m_target.id); }

    bool mergeWith(const QUndoCommand* other) override {
        const auto* next = dynamic_cast<const SetValueCommand*>(other);
        if (next == nullptr || m_target.gesture == 0 ||
            next->m_target.gesture != m_target.gesture || next->m_target.index != m_target.index) {
            return false;
        }
        // The project already holds the newest value; this command keeps the oldest.
        setObsolete(m_value == m_access(DocumentEditor::project(m_document)));
        return true;
    }

private:
    void swap() {
        using std::swap;
        swap(m_access(DocumentEditor::project(m_document)), m_value);
        DocumentEditor::changed(m_document, m_target.change, m_target.keyIndex);
    }

    Document& m_document;
    Target m_target;
    T m_value;  // the value the next undo/redo puts into the project
    Access m_access;
};

// Inserts a key frame (redo) and takes it out again (undo); `insert` false is the reverse.
class KeyFrameListCommand : public QUndoCommand {
public:
    KeyFrameListCommand(Document& document, int keyIndex, KeyFrame key, bool insert,
                        const QString& text)
        : QUndoCommand(text),
          m_document(document),
          m_index(keyIndex),
          m_key(std::move(key)),
          m_insert(insert) {}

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

}  // namespace rotafold::model
