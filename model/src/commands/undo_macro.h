#pragma once
// Undo macros closed by scope: whatever leaves the scope — its end, a return, an exception —
// ends the macro, so that no code path can leave the undo stack with a macro open.

#include <QString>
#include <QUndoStack>
#include <exception>

namespace rotafold::model {

class UndoMacro {
public:
    // Keep: an exception leaves the commands pushed so far as one undo step (each was checked
    // before it was pushed, so the project stays valid). Undo: an exception also undoes them —
    // the step happens whole or not at all.
    enum class OnException { Keep, Undo };

    UndoMacro(QUndoStack& stack, const QString& text, OnException onException = OnException::Keep)
        : m_stack(stack), m_onException(onException), m_exceptions(std::uncaught_exceptions()) {
        m_stack.beginMacro(text);
    }
    ~UndoMacro() {
        m_stack.endMacro();
        if (m_onException == OnException::Undo && std::uncaught_exceptions() > m_exceptions) {
            m_stack.undo();
        }
    }
    UndoMacro(const UndoMacro&) = delete;
    UndoMacro& operator=(const UndoMacro&) = delete;

private:
    QUndoStack& m_stack;
    OnException m_onException;
    int m_exceptions;  // exceptions in flight when the macro began
};

}  // namespace rotafold::model
