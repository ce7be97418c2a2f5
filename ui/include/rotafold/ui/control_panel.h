#pragma once
// The control panel: the numbers of the current frame — fold angle and torsion per control
// point, the ruling angles at the ruling control points, the pose, the metrics — and the
// motion's settings. Values are editable; an edit at an
// interpolated frame first makes it a key frame (one undo step with the edit).

#include <QWidget>
#include <functional>

class QAction;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableWidget;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class WrappedText;

class ControlPanel : public QWidget {
    Q_OBJECT

public:
    // The actions become buttons (Motion ▸ Optimise Pose, … from the main window).
    ControlPanel(model::Document* document, const QList<QAction*>& actions,
                 QWidget* parent = nullptr);

    QTableWidget* profileTable() const { return m_table; }
    // Left and right ruling angles [°] at the ruling control points (columns 1 and 2 editable).
    QTableWidget* rulingTable() const { return m_rulingTable; }
    QSpinBox* rulingControlPoints() const { return m_rulingPoints; }
    QLabel* rulingForm() const { return m_rulingForm; }
    QDoubleSpinBox* poseField(int index) const { return m_pose[index]; }  // a, b, ψ, x, y, z
    QComboBox* interpolation() const { return m_interpolation; }
    QSpinBox* editSamples() const { return m_samples; }
    QDoubleSpinBox* paperThickness() const { return m_paperThickness; }
    const WrappedText* metrics() const { return m_metrics; }
    void setConfirmNewKeyFrame(std::function<bool(int frame)> confirm) {
        m_confirm = std::move(confirm);
    }

signals:
    void statusMessage(const QString& message);

private:
    void refresh();
    void refreshRulings();
    void refreshSettings();
    // Runs one edit of the current frame as a gesture (one undo step with a new key frame).
    void editCurrentFrame(const std::function<void(int keyIndex)>& edit);
    void editPose();

    model::Document* m_document;
    QLabel* m_frame;
    QLineEdit* m_name;
    QTableWidget* m_table;
    QTableWidget* m_rulingTable;
    QSpinBox* m_rulingPoints;
    QLabel* m_rulingForm;
    QAction* m_foldForm;
    QDoubleSpinBox* m_pose[6];
    QComboBox* m_interpolation;
    QCheckBox* m_optimiseEveryFrame;
    QSpinBox* m_frameCount;
    QSpinBox* m_samples;
    QDoubleSpinBox* m_paperThickness;
    WrappedText* m_metrics;
    bool m_refreshing = false;
    std::function<bool(int)> m_confirm;
};

}  // namespace rotafold::ui
