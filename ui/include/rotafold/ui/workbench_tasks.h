#pragma once
// The workbench's long tasks, one at a time on the window's background task (progress in the
// status bar, Cancel): the poses of every key frame, the shape of a frame, Generate Motion, Make
// It Fold, the evaluation at the export sampling, the exports. Each works on a snapshot of the
// project and applies its result only when the project did not change meanwhile.

#include <QObject>
#include <QString>

#include "rotafold/export_job.h"
#include "rotafold/motion_generator.h"
#include "rotafold/repair.h"
#include "rotafold/shape_optimizer.h"
#include "rotafold/ui/export_dialog.h"

class QDialog;

namespace rotafold::model {
class Document;
}
namespace rotafold::render {
struct AnimationView;
}

namespace rotafold::ui {

class BackgroundTask;
class MainWindow;

class WorkbenchTasks : public QObject {
    Q_OBJECT

public:
    // Reports to `window` (status bar, errors, the metrics chart, the 3D view's camera).
    WorkbenchTasks(MainWindow& window, model::Document& document, BackgroundTask& task);

    // Each returns false when it cannot start (another long task runs, nothing to work on).
    bool optimisePoseInAllFrames();
    bool optimiseShapeOfCurrentFrame(const ShapeOptimizerOptions& options);
    bool generateMotion(const MotionGenerationOptions& options);
    // Make It Fold (repair.h): the alternatives in a RepairDialog; the one applied replaces the
    // pattern and the key frames as one undo step, optionally followed by Generate Motion with
    // the remembered options.
    bool makeItFold(const RepairOptions& options);
    // The note after a generated motion that misses a tolerance: the worst frames that miss,
    // and what to do next (Allow More Key Frames at the key-frame limit, Make It Fold… when no
    // final state closes).
    void showMissesNote(const MotionGeneration& result, const MotionGenerationOptions& options);
    bool evaluateAtHighSampling();
    // `why`: the reason it cannot start (a bad file or option).
    bool startExport(const ExportRequest& request, QString* why);

signals:
    void exportFinished(int files);
    // The repair's dialog is open (tests, scripting).
    void repairShown(QDialog* dialog);

private:
    void renderAnimation(const ExportJob& job, const Project& project,
                         const ExportResult& evaluated, const render::AnimationView& view);

    MainWindow& m_window;
    model::Document* m_document;
    BackgroundTask& m_task;
};

}  // namespace rotafold::ui
