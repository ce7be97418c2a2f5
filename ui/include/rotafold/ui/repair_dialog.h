#pragma once
// Motion ▸ Make It Fold…'s result: the alternatives the repair found (repair.h), each with what
// it changed, where it closes, its gaps, crossings and collisions, and a 3D preview of its closed
// state; Apply (optionally going on to Generate Motion) or Close. When none closes it says what
// was searched and the best found.

#include <QDialog>

#include "rotafold/repair.h"

class QLabel;
class QListWidget;
class QPushButton;

namespace rotafold::ui {

class Viewport3D;

class RepairDialog : public QDialog {
    Q_OBJECT

public:
    RepairDialog(Repair repair, QWidget* parent = nullptr);

    const Repair& repair() const { return m_repair; }
    // The alternative selected (−1: none), whether Apply asked to go on to Generate Motion.
    int chosenAlternative() const;
    bool generateAfterwards() const { return m_generate; }

    QListWidget* alternativeList() const { return m_list; }
    Viewport3D* preview() const { return m_preview; }
    QPushButton* applyButton() const { return m_apply; }
    QPushButton* applyAndGenerateButton() const { return m_applyAndGenerate; }
    // The text of the selected alternative's changes.
    QString detailsText() const;

private:
    void showAlternative(int index);

    Repair m_repair;
    QLabel* m_summary = nullptr;
    QListWidget* m_list = nullptr;
    QLabel* m_details = nullptr;
    Viewport3D* m_preview = nullptr;
    QPushButton* m_apply = nullptr;
    QPushButton* m_applyAndGenerate = nullptr;
    bool m_generate = false;
};

}  // namespace rotafold::ui
