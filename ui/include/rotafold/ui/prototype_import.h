#pragma once
// File ▸ Import ▸ Research Prototype Files…: the prototype's curve-parameter file and its pose
// file turned into a project (rotafold/prototype_files.h), with the mapping shown before it is
// opened; and File ▸ Import ▸ Prototype Ruling File…, which designs the current frame by a
// ruling file of the prototype.

#include <QDialog>
#include <optional>

#include "rotafold/prototype_files.h"

class QLabel;
class QMainWindow;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class PrototypeImportDialog : public QDialog {
    Q_OBJECT

public:
    explicit PrototypeImportDialog(QWidget* parent = nullptr);

    QLineEdit* curveFile() const { return m_curve; }
    QLineEdit* poseFile() const { return m_pose; }
    QSpinBox* segments() const { return m_segments; }
    QPlainTextEdit* report() const { return m_report; }
    // The imported project, when the files as given import (the OK button is enabled then).
    const std::optional<PrototypeImport>& imported() const { return m_imported; }
    // Reads the files again and shows the mapping or why they do not import.
    void preview();

private:
    QLineEdit* m_curve;
    QLineEdit* m_pose;
    QSpinBox* m_segments;
    QPlainTextEdit* m_report;
    QPushButton* m_ok;
    std::optional<PrototypeImport> m_imported;
};

// Designs the current frame of `document` by the ruling file at `path` (one undo step with the
// key frame it may make). Returns the message to show: what was set, or why it was refused.
QString importRulingFile(model::Document& document, const QString& path, bool* ok = nullptr);

// The menu actions: the dialog, then the imported project opened untitled (Save asks for a
// project file); a file dialog, then the ruling file applied, with the outcome in the window's
// status bar or an error box.
void importPrototypeFiles(QMainWindow* window, model::Document& document);
void importRulingFileOfFrame(QMainWindow* window, model::Document& document);

}  // namespace rotafold::ui
