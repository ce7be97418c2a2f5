// Latency of the workbench (Google Benchmark, under a display: xvfb-run): from a simulated
// mouse event to the repainted 3D frame. Target ≤ 16 ms at the editing sampling (one 60 Hz
// frame). Each iteration sends one drag event, which pushes the edit, re-evaluates the current
// frame, rebuilds the VTK scene, and then repaints the 3D view and waits for OpenGL to finish.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QChartView>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QProcess>
#include <QRegularExpression>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "rotafold/model/document.h"
#include "rotafold/ui/background_task.h"
#include "rotafold/ui/main_window.h"
#include "rotafold/ui/parameter_graphs.h"
#include "rotafold/ui/viewport_3d.h"

namespace {

using rotafold::model::Document;
using rotafold::ui::MainWindow;
using rotafold::ui::ParameterGraphs;
using rotafold::ui::Viewport3D;

struct Workbench {
    Document document;
    MainWindow window{&document};
    Workbench(int frame, int creaseSamples) {
        document.open(ROTAFOLD_EXAMPLE_FILE);
        if (creaseSamples != document.project().editSampling.creaseSamples) {
            document.setEditCreaseSamples(creaseSamples);
        }
        document.setCurrentFrame(frame);
        window.resize(1400, 900);
        window.show();
        if (!QTest::qWaitForWindowExposed(&window)) {
            std::fprintf(stderr, "the window was not exposed\n");
        }
        document.waitForMotionEvaluation();
        QTest::qWait(100);
    }
    ~Workbench() { document.undoStack()->setClean(); }

    // Paints the 3D view now and waits until OpenGL has drawn it.
    void repaintAndFinish() {
        Viewport3D* view = window.viewport();
        view->repaint();
        view->makeCurrent();
        QOpenGLContext::currentContext()->functions()->glFinish();
        view->doneCurrent();
    }
};

void sendMove(QWidget* widget, QPointF position, Qt::MouseButton button) {
    QMouseEvent move(QEvent::MouseMove, position, widget->mapToGlobal(position), Qt::NoButton,
                     button, Qt::ControlModifier);
    QCoreApplication::sendEvent(widget, &move);
}

// Ctrl + left drag in the 3D view at the dome key frame: the segment rotates, all six follow.
void poseDragToRepaint(benchmark::State& state) {
    Workbench bench(60, static_cast<int>(state.range(0)));
    Viewport3D* view = bench.window.viewport();
    const QPointF centre = view->rect().center();
    QMouseEvent press(QEvent::MouseButtonPress, centre, view->mapToGlobal(centre), Qt::LeftButton,
                      Qt::LeftButton, Qt::ControlModifier);
    const int commandsBefore = bench.document.undoStack()->count();
    QCoreApplication::sendEvent(view, &press);
    int step = 0;
    for (auto _ : state) {
        sendMove(view, centre + QPointF(1 + step++ % 2, 0), Qt::LeftButton);
        bench.repaintAndFinish();
    }
    QMouseEvent release(QEvent::MouseButtonRelease, centre, view->mapToGlobal(centre),
                        Qt::LeftButton, Qt::NoButton, Qt::ControlModifier);
    QCoreApplication::sendEvent(view, &release);
    // 1: the whole drag is one undo step.
    state.counters["commands"] = bench.document.undoStack()->count() - commandsBefore;
}
BENCHMARK(poseDragToRepaint)->Arg(41)->Arg(81)->Unit(benchmark::kMillisecond);

// Dragging a fold-angle point in the parameter graphs at a key frame.
void graphDragToRepaint(benchmark::State& state) {
    Workbench bench(81, static_cast<int>(state.range(0)));
    ParameterGraphs* graphs = bench.window.parameterGraphs();
    QWidget* chart = graphs->chartView(ParameterGraphs::Profile::FoldAngle)->viewport();
    const QPointF point = graphs->controlPointPosition(ParameterGraphs::Profile::FoldAngle, 2);
    QMouseEvent press(QEvent::MouseButtonPress, point, chart->mapToGlobal(point), Qt::LeftButton,
                      Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(chart, &press);
    int step = 0;
    for (auto _ : state) {
        sendMove(chart, point + QPointF(0, -1 - step++ % 2), Qt::LeftButton);
        bench.repaintAndFinish();
    }
    QMouseEvent release(QEvent::MouseButtonRelease, point, chart->mapToGlobal(point),
                        Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(chart, &release);
}
BENCHMARK(graphDragToRepaint)->Arg(41)->Unit(benchmark::kMillisecond);

// Scrubbing: one frame further along the motion (an interpolated frame, pose re-optimised).
void scrubToRepaint(benchmark::State& state) {
    Workbench bench(40, 41);
    int frame = 40;
    for (auto _ : state) {
        frame = frame == 58 ? 40 : frame + 1;
        bench.document.setCurrentFrame(frame);
        bench.repaintAndFinish();
    }
}
BENCHMARK(scrubToRepaint)->Unit(benchmark::kMillisecond);

// How long the GUI thread is unresponsive while a long task runs in the background: the largest
// gap between the ticks of a 1 ms timer during Motion ▸ Evaluate at High Sampling (120 frames at
// n = 161, pose re-optimised, collisions measured). Target: below one 60 Hz frame (16 ms).
void guiStallDuringHighSamplingEvaluation(benchmark::State& state) {
    Workbench bench(64, 41);
    double largestStall = 0.0, seconds = 0.0;
    for (auto _ : state) {
        QElapsedTimer clock;
        clock.start();
        qint64 last = clock.nsecsElapsed();
        QTimer tick;
        tick.setInterval(1);
        QObject::connect(&tick, &QTimer::timeout, [&] {
            const qint64 now = clock.nsecsElapsed();
            largestStall = std::max(largestStall, (now - last) * 1e-6);
            last = now;
        });
        tick.start();
        if (!bench.window.evaluateAtHighSampling()) {
            state.SkipWithError("the task did not start");
            break;
        }
        bench.window.backgroundTask()->wait(600000);
        seconds = clock.nsecsElapsed() * 1e-9;
    }
    state.counters["max_stall_ms"] = largestStall;
    state.counters["task_s"] = seconds;
}
BENCHMARK(guiStallDuringHighSamplingEvaluation)->Iterations(1)->Unit(benchmark::kMillisecond);

// Start-up: from starting the `rotafold` process on the bundled example to the 3D view's first
// frame with the segments on screen (the application quits there: --quit-after-first-frame).
// Target ≤ 1 s. "Cold" as a new process; the page cache is warm after the first iteration, as it
// is when a user starts the program a second time.
void coldStartToFirstFrame(benchmark::State& state) {
    QTemporaryDir settings;  // the child's settings and layout are not the user's
    QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
    environment.insert("XDG_CONFIG_HOME", settings.path());
    double insideMs = 0.0;
    for (auto _ : state) {
        QProcess rotafold;
        rotafold.setProcessEnvironment(environment);
        rotafold.start(ROTAFOLD_GUI_BINARY, {ROTAFOLD_EXAMPLE_FILE, "--quit-after-first-frame"});
        if (!rotafold.waitForFinished(60000) || rotafold.exitStatus() != QProcess::NormalExit ||
            rotafold.exitCode() != 0) {
            state.SkipWithError(rotafold.readAllStandardError().constData());
            break;
        }
        // The part of the start-up measured inside main(), as the application prints it.
        static const QRegularExpression printed("first frame after ([0-9.]+) ms");
        const QRegularExpressionMatch match =
            printed.match(QString::fromUtf8(rotafold.readAllStandardOutput()));
        if (!match.hasMatch()) {
            state.SkipWithError("rotafold did not report its first frame");
            break;
        }
        insideMs = match.captured(1).toDouble();
    }
    state.counters["after_main_ms"] = insideMs;
}
BENCHMARK(coldStartToFirstFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

int main(int argc, char** argv) {
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
        std::fprintf(stderr, "the GUI benchmarks need a display: run them under xvfb-run\n");
        return 1;
    }
    rotafold::ui::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    QStandardPaths::setTestModeEnabled(true);  // the layout settings are not the user's
    QCoreApplication::setOrganizationName("RotafoldBenchmarks");
    QSettings().clear();
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
