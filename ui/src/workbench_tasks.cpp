// The workbench's long tasks: each runs its work on the background task's worker (progress,
// Cancel) and applies its result on the GUI thread as one undo step, or reports why not.
#include "rotafold/ui/workbench_tasks.h"

#include <QFileInfo>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QStatusBar>
#include <algorithm>
#include <memory>
#include <numbers>

#include "rotafold/error.h"
#include "rotafold/evaluation.h"
#include "rotafold/model/document.h"
#include "rotafold/model/page_painter.h"
#include "rotafold/render/animation_export.h"
#include "rotafold/ui/background_task.h"
#include "rotafold/ui/main_window.h"
#include "rotafold/ui/metrics_chart.h"
#include "rotafold/ui/repair_dialog.h"
#include "rotafold/ui/search_options_dialogs.h"
#include "rotafold/ui/viewport_3d.h"

namespace rotafold::ui {

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;

// Not blocking: the motion is there to look at while the note is read.
QMessageBox* generationNote(QWidget* parent, const QString& text, const char* name) {
    auto* note = new QMessageBox(QMessageBox::Information, QObject::tr("Generate Motion"), text,
                                 QMessageBox::Ok, parent);
    note->setObjectName(name);
    note->setAttribute(Qt::WA_DeleteOnClose);
    return note;
}
}  // namespace

WorkbenchTasks::WorkbenchTasks(MainWindow& window, model::Document& document, BackgroundTask& task)
    : QObject(&window), m_window(window), m_document(&document), m_task(task) {}

bool WorkbenchTasks::optimisePoseInAllFrames() {
    if (m_document->keyFrameCount() == 0) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    auto results = std::make_shared<std::vector<std::optional<PoseOptimization>>>();
    return m_task.start(
        tr("Optimising the pose of %n key frame(s)", nullptr, m_document->keyFrameCount()),
        [snapshot, results](const std::atomic<bool>& cancel, const BackgroundTask::Progress& p) {
            *results = optimiseKeyFramePoses(*snapshot, snapshot->editSampling, &cancel, p);
        },
        [this, snapshot, results](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                m_window.showError(tr("The poses could not be optimised."), error);
                return;
            }
            if (m_document->project().keyFrames != snapshot->keyFrames) {
                m_window.statusBar()->showMessage(
                    tr("The key frames changed while their poses were optimised: nothing "
                       "applied; run it again"),
                    10000);
                return;
            }
            if (cancelled) {
                // The finished key frames are applied; the others keep their poses.
                m_window.statusBar()->showMessage(
                    tr("Cancelled: the finished key frames are applied"), 10000);
            }
            try {
                m_document->applyOptimisedPoses(*results);
            } catch (const Error& e) {
                m_window.showError(tr("The poses could not be applied."),
                                   QString::fromStdString(e.what()));
            }
        });
}

bool WorkbenchTasks::generateMotion(const MotionGenerationOptions& options) {
    if (m_document->keyFrameCount() < 2 || m_task.running()) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    // The curve the chart compares with afterwards: the motion as it is now.
    auto before = std::make_shared<std::vector<double>>();
    for (const FrameResult& frame : m_document->motionFrames()) {
        before->push_back(frame.evaluation.gap.mean);
    }
    auto result = std::make_shared<MotionGeneration>();
    return m_task.start(
        tr("Generating the motion"),
        [snapshot, options, result](const std::atomic<bool>& cancel,
                                    const BackgroundTask::Progress& progress) {
            MotionGenerationOptions run = options;
            run.progress = progress;
            *result = rotafold::generateMotion(*snapshot, run, &cancel);
        },
        [this, snapshot, before, result, options](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                m_window.showError(tr("The motion could not be generated."), error);
                return;
            }
            if (cancelled || result->stop == MotionGenerationStop::Cancelled) {
                m_window.statusBar()->showMessage(
                    tr("Motion generation cancelled: nothing changed"), 10000);
                return;
            }
            if (m_document->project() != *snapshot) {
                m_window.statusBar()->showMessage(
                    tr("The project changed during the motion generation: "
                       "nothing applied; run it again"),
                    10000);
                return;
            }
            const QString summary = QString::fromStdString(result->summary());
            try {
                const QString text =
                    (result->gap == GapDefinition::Material
                         ? tr("Generate the motion (%1 key frames, worst mean material gap %2 mm)")
                         : tr("Generate the motion (%1 key frames, worst mean gap %2 mm)"))
                        .arg(result->project.keyFrames.size())
                        .arg(result->worstMeanGap, 0, 'f', 3);
                if (m_document->applyGeneratedMotion(result->project, text)) {
                    if (static_cast<int>(before->size()) == snapshot->motion.frameCount) {
                        m_window.metricsChart()->setComparisonGaps(
                            *before, tr("mean gap before generation [mm]"));
                    }
                }
                m_window.statusBar()->showMessage(tr("Motion generated: %1").arg(summary), 30000);
                if (result->stop != MotionGenerationStop::WithinTolerance) {
                    showMissesNote(*result, options);
                } else if (result->finalFoldMoved) {
                    // It met the tolerances at another fold than the one asked: say so, since
                    // the shape is not the one the designer drew the final key frame for.
                    generationNote(
                        &m_window,
                        tr("The final key frame was folded to a mean fold of %1° (you asked for "
                           "%2°), where its seam closes: near your fold no shape closes it. "
                           "Edit ▸ Undo restores the motion from before; to keep your fold, turn "
                           "off \"Fold to where the seam closes\" in Generate Motion.\n\n%3")
                            .arg(result->finalMeanFold / kDegree, 0, 'f', 1)
                            .arg(result->askedFinalMeanFold / kDegree, 0, 'f', 1)
                            .arg(summary),
                        "FinalFoldMovedNote")
                        ->open();
                }
            } catch (const Error& e) {
                m_window.showError(tr("The generated motion could not be applied."),
                                   QString::fromStdString(e.what()));
            }
        });
}

void WorkbenchTasks::showMissesNote(const MotionGeneration& result,
                                    const MotionGenerationOptions& options) {
    const QString summary = QString::fromStdString(result.summary());
    // Which frames miss, and by how much: the worst few.
    QString misses;
    constexpr std::size_t kListed = 6;
    for (std::size_t k = 0; k < std::min(kListed, result.misses.size()); ++k) {
        const MotionGenerationMiss& miss = result.misses[k];
        misses += (result.gap == GapDefinition::Material
                       ? tr("\n  frame %1 (%2): mean material gap %3 mm, "
                            "largest %4 mm")
                       : tr("\n  frame %1 (%2): mean gap %3 mm, largest %4 mm"))
                      .arg(miss.frame)
                      .arg(QString::fromStdString(miss.why))
                      .arg(miss.meanGap, 0, 'f', 3)
                      .arg(miss.maxGap, 0, 'f', 3);
        if (miss.collisionDepth > 0.0) {
            misses += tr(", %1 mm deep").arg(miss.collisionDepth, 0, 'f', 3);
        }
    }
    if (result.misses.size() > kListed) {
        misses += tr("\n  … and %1 more").arg(result.misses.size() - kListed);
    }
    const bool open = result.stop == MotionGenerationStop::FinalStateOpen;
    QMessageBox* note =
        generationNote(&m_window,
                       (open ? tr("No final state of this crease pattern closes, so no motion "
                                  "can: Make It Fold… proposes the patterns nearest to it that "
                                  "do. The motion is applied as the best found (Edit ▸ Undo "
                                  "restores the motion from before).")
                             : tr("The generated motion does not meet every tolerance. It is "
                                  "applied as the best found; refine it by hand or generate "
                                  "again with other options (Edit ▸ Undo restores the motion "
                                  "from before).")) +
                           tr("\n\n%1\n\nFrames that miss:%2\n\nFinal state: %3")
                               .arg(summary, misses, QString::fromStdString(result.finalSearch)),
                       "MotionGenerationNote");
    if (open) {
        // No state closes this pattern: offer the patterns nearest it that do.
        QPushButton* repair = note->addButton(tr("Make It Fold…"), QMessageBox::AcceptRole);
        repair->setObjectName("MakeItFold");
        connect(repair, &QPushButton::clicked, this, [this] {
            RepairOptions repairOptions = rememberedRepairOptions();
            if (askRepairOptions(&m_window, repairOptions)) {
                makeItFold(repairOptions);
            }
        });
    }
    if (result.stop == MotionGenerationStop::KeyFrameLimit) {
        // The limit was what stopped it: offer the same run with more room, from
        // the motion just applied (its optimised final key frame is kept).
        QPushButton* more = note->addButton(tr("Allow %1 Key Frames").arg(options.maxKeyFrames + 4),
                                            QMessageBox::AcceptRole);
        more->setObjectName("AllowMoreKeyFrames");
        connect(more, &QPushButton::clicked, this, [this, options] {
            MotionGenerationOptions wider = options;
            wider.maxKeyFrames += 4;
            generateMotion(wider);
        });
    }
    note->open();
}

bool WorkbenchTasks::makeItFold(const RepairOptions& options) {
    if (m_document->keyFrameCount() < 2 || m_task.running()) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    auto result = std::make_shared<Repair>();
    return m_task.start(
        tr("Searching patterns that fold"),
        [snapshot, options, result](const std::atomic<bool>& cancel,
                                    const BackgroundTask::Progress& progress) {
            RepairOptions run = options;
            run.progress = progress;
            *result = repairDesign(*snapshot, run, &cancel);
        },
        [this, snapshot, result](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                m_window.showError(tr("The design could not be repaired."), error);
                return;
            }
            if (cancelled || result->cancelled) {
                m_window.statusBar()->showMessage(tr("Make It Fold cancelled: nothing changed"),
                                                  10000);
                return;
            }
            if (m_document->project() != *snapshot) {
                m_window.statusBar()->showMessage(
                    tr("The project changed during the search: nothing applied; run it again"),
                    10000);
                return;
            }
            if (result->alreadyCloses) {
                auto* note = new QMessageBox(QMessageBox::Information, tr("Make It Fold"),
                                             QString::fromStdString(result->summary()),
                                             QMessageBox::Ok, &m_window);
                note->setObjectName("RepairNotNeededNote");
                note->setAttribute(Qt::WA_DeleteOnClose);
                note->open();
                return;
            }
            auto* dialog = new RepairDialog(*result, &m_window);
            dialog->setAttribute(Qt::WA_DeleteOnClose);
            connect(dialog, &QDialog::accepted, this, [this, dialog, snapshot] {
                const int chosen = dialog->chosenAlternative();
                if (chosen < 0) {
                    return;
                }
                if (m_document->project() != *snapshot) {
                    m_window.statusBar()->showMessage(
                        tr("The project changed meanwhile: nothing applied; run it again"), 10000);
                    return;
                }
                const RepairAlternative& a =
                    dialog->repair().alternatives[static_cast<std::size_t>(chosen)];
                try {
                    m_document->applyRepairedDesign(a.project,
                                                    tr("Make it fold (%1, creases moved %2 mm)")
                                                        .arg(QString::fromStdString(a.family))
                                                        .arg(a.distance, 0, 'f', 1));
                } catch (const Error& e) {
                    m_window.showError(tr("The repaired design could not be applied."),
                                       QString::fromStdString(e.what()));
                    return;
                }
                m_window.statusBar()->showMessage(
                    tr("Repaired: %1").arg(QString::fromStdString(a.describe())), 30000);
                if (dialog->generateAfterwards()) {
                    generateMotion(rememberedGenerationOptions());
                }
            });
            dialog->open();
            emit repairShown(dialog);
        });
}

bool WorkbenchTasks::optimiseShapeOfCurrentFrame(const ShapeOptimizerOptions& options) {
    if (m_document->keyFrameCount() == 0 || m_task.running()) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    const int frame = m_document->currentFrame();
    const FrameResult start = m_document->currentFrameResult();
    auto result = std::make_shared<ShapeOptimization>();
    return m_task.start(
        tr("Optimising the shape of frame %1").arg(frame),
        [snapshot, start, options, result](const std::atomic<bool>& cancel,
                                           const BackgroundTask::Progress& progress) {
            ShapeOptimizerOptions run = options;
            run.progress = progress;
            run.pose.gapSamples = snapshot->editSampling.gapSamples;  // as the frame is measured
            run.collisions.contactTolerance = snapshot->motion.paperThickness;  // as it is shown
            const SegmentBuilder search =
                makeBuilder(*snapshot, searchSampling(snapshot->editSampling));
            const SegmentBuilder verification = makeBuilder(*snapshot, snapshot->exportSampling);
            *result =
                optimiseShape(search, start.state.fold, start.pose, run, &cancel, &verification);
        },
        [this, snapshot, frame, result](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                m_window.showError(tr("The shape could not be optimised."), error);
                return;
            }
            if (m_document->project() != *snapshot) {
                m_window.statusBar()->showMessage(
                    tr("The project changed during the shape optimisation: "
                       "nothing applied; run it again"),
                    10000);
                return;
            }
            try {
                const bool applied = m_document->applyOptimisedShape(frame, *result);
                const QString summary = QString::fromStdString(result->summary());
                m_window.statusBar()->showMessage(
                    applied ? tr("Frame %1 optimised%2: %3")
                                  .arg(frame)
                                  .arg(cancelled ? tr(" (cancelled, the best so far)") : QString(),
                                       summary)
                            : tr("No better shape found for frame %1: %2").arg(frame).arg(summary),
                    20000);
            } catch (const Error& e) {
                m_window.showError(tr("The optimised shape could not be applied."),
                                   QString::fromStdString(e.what()));
            }
        });
}

bool WorkbenchTasks::evaluateAtHighSampling() {
    if (m_document->keyFrameCount() == 0) {
        return false;
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    auto gaps = std::make_shared<std::vector<double>>();
    return m_task.start(
        tr("Evaluating %1 frames at n = %2")
            .arg(snapshot->motion.frameCount)
            .arg(snapshot->exportSampling.creaseSamples),
        [snapshot, gaps](const std::atomic<bool>& cancel, const BackgroundTask::Progress& p) {
            MotionEvaluator evaluator;
            MotionEvaluationOptions options;
            options.sampling = snapshot->exportSampling;
            const MotionEvaluationReport report =
                evaluator.evaluate(*snapshot, options, &cancel, p);
            if (!report.cancelled) {
                for (const FrameResult& frame : evaluator.frames()) {
                    gaps->push_back(frame.evaluation.gap.mean);
                }
            }
        },
        [this, snapshot, gaps](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                m_window.showError(tr("The motion could not be evaluated."), error);
            } else if (!cancelled && m_document->project() == *snapshot) {
                m_window.metricsChart()->setHighSamplingGaps(
                    *gaps, snapshot->exportSampling.creaseSamples);
                m_window.statusBar()->showMessage(
                    tr("Largest mean gap at n = %1: %2 mm")
                        .arg(snapshot->exportSampling.creaseSamples)
                        .arg(*std::max_element(gaps->begin(), gaps->end()), 0, 'f', 4),
                    10000);
            }
        });
}

bool WorkbenchTasks::startExport(const ExportRequest& request, QString* why) {
    auto refuse = [why](const QString& reason) {
        if (why) {
            *why = reason;
        }
        return false;
    };
    if (m_task.running()) {
        return refuse(tr("Another long task is running; wait for it or cancel it."));
    }
    auto snapshot = std::make_shared<Project>(m_document->project());
    const ExportJob job = exportJob(request, *snapshot, m_document->currentFrame());
    try {
        validate(job, *snapshot);  // before any work, with the reason
    } catch (const Error& error) {
        QString reason = QString::fromStdString(error.what());
        reason[0] = reason[0].toUpper();
        return refuse(reason + '.');
    }
    auto result = std::make_shared<ExportResult>();
    BackgroundTask::Work work = [snapshot, job, result](const std::atomic<bool>& cancel,
                                                        const BackgroundTask::Progress& progress) {
        *result = runExport(*snapshot, job, model::pageWriters(), &cancel, progress);
    };
    render::AnimationView view;
    if (request.fromCurrentView) {
        view.camera = m_window.viewport()->cameraView();
    }
    view.display = m_window.displayOptions();
    view.gapColours = m_window.gapColoursAction()->isChecked();
    return m_task.start(
        tr("Exporting %1").arg(QFileInfo(request.path).fileName()), std::move(work),
        [this, job, snapshot, result, view](bool cancelled, const QString& error) {
            if (!error.isEmpty()) {
                m_window.showError(tr("The export failed; nothing was written."), error);
                return;
            }
            // A Cancel after the files were written came too late: they are reported as exported.
            if (cancelled && result->files.empty()) {
                m_window.statusBar()->showMessage(tr("Export cancelled: nothing written"), 10000);
                return;
            }
            if (job.kind == ExportKind::Animation) {
                renderAnimation(job, *snapshot, *result, view);
                return;
            }
            const QString shown = QString::fromStdString(result->files.front().string());
            const int count = static_cast<int>(result->files.size());
            QString message = count == 1 ? tr("Exported %1").arg(shown)
                                         : tr("Exported %n files: %1 …", nullptr, count).arg(shown);
            if (result->sheet.vertices > 0) {
                // The sheet layout: how large the mesh is and how well it holds the frames.
                message += tr(" — one sheet of %1 vertices, %n frame(s); edges within %2 mm of "
                              "the paper, seam closed by moving it up to %3 mm",
                              nullptr, result->frameCount)
                               .arg(result->sheet.vertices)
                               .arg(result->sheet.isometryError, 0, 'g', 2)
                               .arg(result->sheet.seamError, 0, 'g', 2);
            }
            m_window.statusBar()->showMessage(message, 20000);
            emit exportFinished(count);
        });
}

// The evaluated frames drawn on the GUI thread (OpenGL lives there) by the render loop every
// animation export shares, with a progress dialog whose Cancel stops it.
void WorkbenchTasks::renderAnimation(const ExportJob& job, const Project& project,
                                     const ExportResult& evaluated,
                                     const render::AnimationView& view) {
    const int frames = static_cast<int>(evaluated.animationFrames.size());
    QProgressDialog progress(
        tr("Rendering %1…").arg(QString::fromStdString(job.path.filename().string())), tr("Cancel"),
        0, frames, &m_window);
    progress.setObjectName("AnimationProgress");
    progress.setWindowModality(Qt::WindowModal);
    progress.setMinimumDuration(300);
    try {
        render::OffscreenRenderer renderer(job.animation.width, job.animation.height);
        const auto files = render::writeAnimation(
            renderer, project, evaluated.animationFrames, evaluated.animationResults, job.path,
            job.animation, view, job.sampling.curveSegments, [&progress](int done, int) {
                progress.setValue(done);
                return !progress.wasCanceled();
            });
        progress.setValue(frames);
        m_window.statusBar()->showMessage(tr("Exported %1 (%n frame(s))", nullptr, frames)
                                              .arg(QString::fromStdString(files.front().string())),
                                          10000);
        emit exportFinished(static_cast<int>(files.size()));
    } catch (const CancelledError&) {
        m_window.statusBar()->showMessage(tr("Export cancelled: nothing written"), 10000);
    } catch (const Error& error) {
        progress.cancel();
        m_window.showError(tr("The animation could not be written; nothing was written."),
                           QString::fromStdString(error.what()));
    }
    m_window.viewport()->update();  // the 3D view's context was not current while rendering
}

}  // namespace rotafold::ui
