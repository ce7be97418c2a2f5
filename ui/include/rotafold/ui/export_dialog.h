#pragma once
// File ▸ Export…: what to export (FOLD, a 3D mesh, the printable crease pattern, an animation,
// the tables, the metrics chart), its options and the file. The dialog only describes the
// export (ExportRequest); MainWindow::startExport makes it an ExportJob (export_job.h) and runs
// it with progress and Cancel.

#include <QDialog>
#include <QString>

#include "rotafold/crease_pattern_print.h"
#include "rotafold/export_job.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QSpinBox;
class QStackedWidget;

namespace rotafold::ui {

struct ExportRequest {
    using Kind = rotafold::ExportKind;  // the core's export kinds (export_job.h)
    enum class Frames { Current, KeyFrames, All };

    Kind kind = Kind::Fold;
    QString path;
    Frames frames = Frames::KeyFrames;  // FOLD, meshes and animations
    // The printed crease pattern (with the rulings of the current frame when asked).
    PageSetup page;  // orientation already applied
    PrintStyle style;
    bool rulings = false;
    // Animations.
    int width = 960, height = 720;  // pixels
    double framesPerSecond = 24.0;
    bool fromCurrentView = true;  // the 3D view's camera; otherwise the default view
    // The chart.
    double chartWidthMm = 160.0, chartHeightMm = 90.0, dotsPerInch = 150.0;
    // FOLD and meshes: one sheet or the pieces; the sheet's resolution; a closed solid of the
    // paper's thickness (OBJ, PLY, STL); crease lines in the glTF animation (at framesPerSecond).
    MeshLayout meshLayout = MeshLayout::Sheet;
    double edgeLengthMm = 4.0;
    double isometryToleranceMm = 1e-3;
    bool thicken = false;
    double thicknessMm = 0.1;
    bool creaseLines = true;
};

// The extensions a kind writes, the first the default ("fold"; "obj", "ply", …): the core's.
QStringList exportSuffixes(ExportRequest::Kind kind);

// The job the request describes, for `project` shown at frame `current`.
ExportJob exportJob(const ExportRequest& request, const Project& project, int current);

class ExportDialog : public QDialog {
    Q_OBJECT

public:
    // `baseName`: the project's file name without extension (the default file name).
    explicit ExportDialog(const QString& folder, const QString& baseName,
                          QWidget* parent = nullptr);

    ExportRequest request() const;
    void setRequest(const ExportRequest& request);

    QComboBox* kindBox() const { return m_kind; }
    QComboBox* formatBox() const { return m_format; }
    QLineEdit* pathEdit() const { return m_path; }

    // The last choices, kept between sessions (QSettings "export/…").
    static ExportRequest remembered(const QString& folder, const QString& baseName);
    static void remember(const ExportRequest& request);

private:
    void kindChanged();
    void formatChanged();
    void meshOptionsChanged();
    void browse();

    QComboBox* m_kind = nullptr;
    QComboBox* m_format = nullptr;
    QComboBox* m_frames = nullptr;
    QStackedWidget* m_pages = nullptr;
    QLineEdit* m_path = nullptr;
    // Crease pattern.
    QComboBox* m_pageSize = nullptr;
    QDoubleSpinBox* m_pageWidth = nullptr;
    QDoubleSpinBox* m_pageHeight = nullptr;
    QCheckBox* m_landscape = nullptr;
    QDoubleSpinBox* m_margin = nullptr;
    QDoubleSpinBox* m_overlap = nullptr;
    QComboBox* m_style = nullptr;
    QCheckBox* m_rulings = nullptr;
    // Animation.
    QSpinBox* m_width = nullptr;
    QSpinBox* m_height = nullptr;
    QDoubleSpinBox* m_fps = nullptr;
    QCheckBox* m_currentView = nullptr;
    // Mesh (FOLD and meshes).
    QComboBox* m_meshLayout = nullptr;
    QDoubleSpinBox* m_edgeLength = nullptr;
    QDoubleSpinBox* m_isometryTolerance = nullptr;
    QCheckBox* m_thicken = nullptr;
    QDoubleSpinBox* m_thickness = nullptr;
    QCheckBox* m_creaseLines = nullptr;
    QDoubleSpinBox* m_meshFps = nullptr;
    // Chart.
    QDoubleSpinBox* m_chartWidth = nullptr;
    QDoubleSpinBox* m_chartHeight = nullptr;
    QDoubleSpinBox* m_dpi = nullptr;
    QString m_folder;
    QString m_baseName;
};

}  // namespace rotafold::ui
