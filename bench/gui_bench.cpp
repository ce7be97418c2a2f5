// Latency of the workbench (Google Benchmark, under a display: xvfb-run): from a simulated
// mouse event to the repainted frame. Target: the GUI thread's own work per mouse event of a drag
// ≤ 8 ms at n = 161 (half a 60 Hz frame), measured apart from the software rasteriser. Each
// iteration of a drag benchmark sends one mouse move, which pushes the edit, re-evaluates the
// current frame and rebuilds the VTK scene; then the 3D view is repainted and OpenGL waited
// for, and the other views' queued repaints are run.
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
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>

#include "rotafold/model/document.h"
#include "rotafold/ui/background_task.h"
#include "rotafold/ui/crease_editor.h"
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

void sendMouse(QWidget* widget, QEvent::Type type, QPointF position, Qt::MouseButton button,
               Qt::MouseButtons buttons, Qt::KeyboardModifiers modifiers) {
    QMouseEvent event(type, position, widget->mapToGlobal(position), button, buttons, modifiers);
    QCoreApplication::sendEvent(widget, &event);
}

// The CPU time of the calling thread [ns]: the GUI thread's own work, without the X server's
// and the software rasteriser's threads (llvmpipe draws on threads of its own).
double threadCpuNs() {
    timespec now{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) * 1e9 + static_cast<double>(now.tv_nsec);
}

// One drag on `target`: a press at `from`, then per iteration a move to `from` plus one or two
// times `step`, and a release after the last. Each mouse event is followed by the repaints it
// queued (the 3D view, the graphs, the panels) and a glFinish(). Counters, per mouse event, of
// the GUI thread's processor time in ms:
//   gui_ms     its own work: the edit, the current frame's evaluation, the 3D scene's geometry,
//              the other views' repaints (the target: ≤ 8 ms at n = 161);
//   event_ms   of which the mouse event itself (up to the repaints);
//   render_ms  the 3D view's drawing on the GUI thread: VTK and the OpenGL driver, with the share
//              of Mesa's software rasteriser (llvmpipe) that runs there, which a GPU takes over;
// and the drag's undo steps (`commands`, 1). The benchmark's time is the wall time per event,
// with llvmpipe's own threads and the X server.
void timedDrag(benchmark::State& state, Workbench& bench, QWidget* target, QPointF from,
               QPointF step, Qt::KeyboardModifiers modifiers) {
    Viewport3D* view = bench.window.viewport();
    const int commandsBefore = bench.document.undoStack()->count();
    sendMouse(target, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton, modifiers);
    QCoreApplication::processEvents();
    double totalNs = 0.0, eventNs = 0.0, renderNs = 0.0;
    int moves = 0;
    for (auto _ : state) {
        const QPointF to = from + (1 + moves++ % 2) * step;
        const double started = threadCpuNs();
        const double renderBefore = view->renderThreadNanoseconds();
        sendMouse(target, QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, modifiers);
        eventNs += threadCpuNs() - started;
        bench.repaintAndFinish();
        QCoreApplication::processEvents();
        totalNs += threadCpuNs() - started;
        renderNs += view->renderThreadNanoseconds() - renderBefore;
    }
    sendMouse(target, QEvent::MouseButtonRelease, from, Qt::LeftButton, Qt::NoButton, modifiers);
    const double events = std::max<double>(1.0, static_cast<double>(state.iterations()));
    state.counters["gui_ms"] = (totalNs - renderNs) * 1e-6 / events;
    state.counters["event_ms"] = eventNs * 1e-6 / events;
    state.counters["render_ms"] = renderNs * 1e-6 / events;
    state.counters["commands"] = bench.document.undoStack()->count() - commandsBefore;
}

// Ctrl + left drag in the 3D view at the dome key frame: the segment rotates, all N follow.
void poseDrag(benchmark::State& state) {
    Workbench bench(60, static_cast<int>(state.range(0)));
    Viewport3D* view = bench.window.viewport();
    timedDrag(state, bench, view, view->rect().center(), QPointF(1, 0), Qt::ControlModifier);
}
BENCHMARK(poseDrag)->ArgName("n")->Arg(41)->Arg(161)->Unit(benchmark::kMillisecond);

// Dragging a fold-angle point in the parameter graphs at a key frame.
void graphPointDrag(benchmark::State& state) {
    Workbench bench(81, static_cast<int>(state.range(0)));
    ParameterGraphs* graphs = bench.window.parameterGraphs();
    QWidget* chart = graphs->chartView(ParameterGraphs::Profile::FoldAngle)->viewport();
    timedDrag(state, bench, chart,
              graphs->controlPointPosition(ParameterGraphs::Profile::FoldAngle, 2), QPointF(0, -1),
              Qt::NoModifier);
}
BENCHMARK(graphPointDrag)->ArgName("n")->Arg(41)->Arg(161)->Unit(benchmark::kMillisecond);

// Dragging a curvature control point of the crease in the crease pattern: the pattern changes,
// so every frame's shape does.
void creasePointDrag(benchmark::State& state) {
    Workbench bench(81, static_cast<int>(state.range(0)));
    rotafold::ui::CreaseCanvas* canvas = bench.window.creaseEditor()->canvas();
    timedDrag(state, bench, canvas, canvas->controlPointPosition(1), QPointF(0, -1),
              Qt::NoModifier);
}
BENCHMARK(creasePointDrag)->ArgName("n")->Arg(41)->Arg(161)->Unit(benchmark::kMillisecond);

// Turning a ruling in the rulings mode of the crease pattern at a key frame: the fold angle and
// torsion are fitted to the rulings at every move.
void rulingDrag(benchmark::State& state) {
    Workbench bench(81, static_cast<int>(state.range(0)));
    rotafold::ui::CreaseCanvas* canvas = bench.window.creaseEditor()->canvas();
    canvas->setRulingsMode(true);
    const rotafold::RulingHandle handle{1, rotafold::Side::Left};
    const QPointF at = canvas->rulingHandlePosition(handle);
    // Where the handle is when the ruling has turned by half a degree: the drag turns it by one
    // and two half degrees in turn.
    const double angle = canvas->shownRulings().leftAngle[handle.index];
    const QPointF step =
        canvas->rulingHandlePosition(handle, angle + 0.5 * 3.14159265358979 / 180) - at;
    timedDrag(state, bench, canvas, at, step, Qt::NoModifier);
}
BENCHMARK(rulingDrag)->ArgName("n")->Arg(41)->Arg(161)->Unit(benchmark::kMillisecond);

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
