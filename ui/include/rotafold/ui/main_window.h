#pragma once
// The workbench: every pane is a dock the user can move, float and hide — the 3D view, the
// crease editor, the parameter graphs, the control panel, the timeline, the metrics chart and
// the undo history — with the File, Edit, View, Motion and Help menus. It observes the Document
// and changes the project only through the document's edits.

#include <QMainWindow>
#include <QStringList>
#include <functional>
#include <optional>
#include <vector>

#include "rotafold/model/document.h"
#include "rotafold/motion.h"
#include "rotafold/motion_generator.h"
#include "rotafold/repair.h"
#include "rotafold/shape_optimizer.h"
#include "rotafold/ui/export_dialog.h"
#include "rotafold/ui/viewport_3d.h"
#include "rotafold/ui/workbench_actions.h"

class QAction;
class QActionGroup;
class QComboBox;
class QDockWidget;
class QMenu;
class QUndoView;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class BackgroundTask;
class ControlPanel;
class CreaseEditor;
class MetricsChart;
class ParameterGraphs;
class StatusText;
class Timeline;
class Viewport3D;
class WorkbenchTasks;

class MainWindow : public QMainWindow {
    Q_OBJECT

public:
    explicit MainWindow(model::Document* document, QWidget* parent = nullptr);
    ~MainWindow() override;

    Viewport3D* viewport() const { return m_viewport; }
    QDockWidget* viewportDock() const { return m_viewportDock; }
    CreaseEditor* creaseEditor() const { return m_creaseEditor; }
    ParameterGraphs* parameterGraphs() const { return m_graphs; }
    ControlPanel* controlPanel() const { return m_controlPanel; }
    Timeline* timeline() const { return m_timeline; }
    MetricsChart* metricsChart() const { return m_metricsChart; }
    QUndoView* undoView() const { return m_undoView; }
    BackgroundTask* backgroundTask() const { return m_task; }
    QComboBox* keyFrameSelector() const { return m_keyFrameSelector; }
    // Every action of the menus, by name.
    const WorkbenchActions& actions() const { return m_actions; }
    QAction* gapColoursAction() const { return m_actions.gapColours; }
    // Every dock, in View-menu order.
    QList<QDockWidget*> docks() const;

    // Opens a project; on failure shows the error and keeps the current project. Returns success.
    bool openFile(const QString& path);
    // Loads a bundled example as a new, untitled project.
    // `name` is one of the bundled examples' file names (empty: the origami sphere).
    bool newFromExample(const QString& name = QString());
    // Puts every dock where a new installation has it.
    void resetLayout();
    // The long tasks (workbench_tasks.h): each false when it cannot start (another long task
    // runs). The poses of every key frame (Motion menu); the shape of the current frame,
    // searched at the editing sampling and checked at the export sampling (Motion ▸ Optimise
    // Shape of This Frame…); Motion ▸ Generate Motion… (the result replaces the key frames as one
    // undo step and the metrics chart keeps the gaps from before as a reference curve); every
    // frame at the export sampling (the metrics chart's high curve); an export (File ▸ Export…:
    // `why` says why it cannot start).
    bool optimisePoseInAllFrames();
    bool optimiseShapeOfCurrentFrame(const ShapeOptimizerOptions& options);
    bool generateMotion(const MotionGenerationOptions& options);
    // Motion ▸ Make It Fold…: the alternatives in a dialog; the one applied is one undo step.
    bool makeItFold(const RepairOptions& options);
    WorkbenchTasks* tasks() const { return m_tasks; }
    bool evaluateAtHighSampling();
    bool startExport(const ExportRequest& request, QString* why = nullptr);

    // What the 3D view shows of the segments (for exports that draw it).
    DisplayOptions displayOptions() const;
    // A warning with its details, over the window.
    void showError(const QString& what, const QString& detail);

signals:
    // An export finished and wrote `files` files (tests, scripting).
    void exportFinished(int files);

public slots:
    void showStatusMessage(const QString& message);

protected:
    // Saves the window geometry and the dock layout for the next session.
    void closeEvent(QCloseEvent* event) override;

private:
    void createDocks();
    void createActions();
    void refreshKeyFrames();
    void showCurrentFrame();
    void frameWholeMotion();
    void updateTitle();
    void updateActions();
    void addRecentFile(const QString& path);
    void refreshRecentFiles();
    void showPreferences();
    void exportProject();
    void openUserGuide();
    void optimisePoseOfCurrentFrame();
    // With unsaved changes: asks Save / Discard / Cancel; true when the caller may go on.
    bool maybeSave();
    // Asks (when the preference says so) before an interpolated frame becomes a key frame.
    bool confirmNewKeyFrame(int frame);
    // Saves to the document's file (asking for one when it has none, or when `askForPath`);
    // false when the user cancelled or the save failed (the error is shown).
    bool saveProject(bool askForPath);
    QDockWidget* addPane(QWidget* pane, const QString& title, const QString& name);

    model::Document* m_document;
    Viewport3D* m_viewport = nullptr;
    QDockWidget* m_viewportDock = nullptr;
    CreaseEditor* m_creaseEditor = nullptr;
    ParameterGraphs* m_graphs = nullptr;
    ControlPanel* m_controlPanel = nullptr;
    Timeline* m_timeline = nullptr;
    MetricsChart* m_metricsChart = nullptr;
    QUndoView* m_undoView = nullptr;
    QList<QDockWidget*> m_docks;
    BackgroundTask* m_task = nullptr;
    WorkbenchTasks* m_tasks = nullptr;
    QComboBox* m_keyFrameSelector = nullptr;
    StatusText* m_metrics = nullptr;
    WorkbenchActions m_actions;
    int m_poseDragKey = -1;  // the key frame a running pose drag edits, −1 when refused
    std::optional<model::Document::Gesture> m_poseGesture;
};

}  // namespace rotafold::ui
