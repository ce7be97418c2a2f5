// Latency of the workbench (Google Benchmark, under a display: xvfb-run): from a simulated
// mouse event to the repainted frame. Target: the GUI thread's own work per mouse event of a drag
// ≤ 8 ms at n = 161 (half a 60 Hz frame), measured apart from the software rasteriser. Each
// iteration of a drag benchmark sends one mouse move, which pushes the edit and has the current
// frame evaluated; then the views' refresh and the window's paint run as the event loop would
// run them (the 3D view, the graphs, the panels; `renders` counts the 3D view's), and OpenGL is
// waited for.
#include <benchmark/benchmark.h>

#include <QApplication>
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
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <sys/syscall.h>
#include <ucontext.h>
#include <unistd.h>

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

    // What the event loop does after an event, then waits until OpenGL has drawn it: the queued
    // calls (the frame's delivery, the charts' scenes) and then the window's paint — the update
    // request, which Qt posts at low priority and, when it was posted by a call this pass ran,
    // delivers on the loop's next pass. Every view the event changed is painted, once.
    void paintQueuedAndFinish() {
        QCoreApplication::processEvents();
        QCoreApplication::sendPostedEvents(nullptr, QEvent::UpdateRequest);
        Viewport3D* view = window.viewport();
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

// ---- Where the GUI thread's time goes: its own work or Mesa's software rasteriser --------------
//
// Under Xvfb every repaint of the window goes through llvmpipe: the 3D view's drawing, and Qt's
// composition of the whole window (with a QOpenGLWidget in it, the widgets' backing store is a
// texture drawn by OpenGL at every flush). Part of that runs on the GUI thread, as Mesa's library
// and as the shader code llvmpipe compiles into anonymous executable memory; a GPU takes all of
// it over. This sampler asks to interrupt the GUI thread every 100 µs of its processor time (the
// kernel delivers one per scheduler tick at most, a few hundred samples per drag: the `samples`
// counter) and records where it was; afterwards each address is attributed, from /proc/self/maps,
// to Mesa (its libraries, or executable memory no file backs: the compiled shaders) or to the rest
// (Qt, VTK, Rotafold, the C library — also where Mesa calls memcpy, so the split errs on our side).
class GuiThreadSampler {
public:
    GuiThreadSampler() {
        struct sigaction action {};
        action.sa_sigaction = &GuiThreadSampler::record;
        action.sa_flags = SA_SIGINFO | SA_RESTART;
        sigemptyset(&action.sa_mask);
        sigaction(SIGPROF, &action, &m_previous);
        sigevent event{};
        event.sigev_notify = SIGEV_THREAD_ID;
        event.sigev_signo = SIGPROF;
        event._sigev_un._tid = static_cast<pid_t>(syscall(SYS_gettid));
        m_armed = timer_create(CLOCK_THREAD_CPUTIME_ID, &event, &m_timer) == 0;
        s_count.store(0);
        if (m_armed) {
            itimerspec every{};
            every.it_interval.tv_nsec = 100000;
            every.it_value.tv_nsec = 100000;
            timer_settime(m_timer, 0, &every, nullptr);
        }
    }
    ~GuiThreadSampler() {
        stop();
        sigaction(SIGPROF, &m_previous, nullptr);
    }
    void stop() {
        if (m_armed) {
            timer_delete(m_timer);
            m_armed = false;
        }
    }
    // The fraction of the samples in Mesa (0 when nothing was sampled).
    double mesaShare() {
        stop();
        const auto mappings = executableMappings();
        const std::size_t count = samples();
        std::size_t mesa = 0;
        for (std::size_t k = 0; k < count; ++k) {
            const std::uintptr_t pc = s_samples[k];
            bool inMesa = true;  // unmapped since: the shaders of a pipeline llvmpipe dropped
            for (const Mapping& m : mappings) {
                if (pc >= m.begin && pc < m.end) {
                    inMesa = m.mesa;
                    break;
                }
            }
            mesa += inMesa ? 1 : 0;
        }
        return count == 0 ? 0.0 : static_cast<double>(mesa) / static_cast<double>(count);
    }
    std::size_t samples() const { return std::min<std::size_t>(s_count.load(), kCapacity); }

private:
    struct Mapping {
        std::uintptr_t begin, end;
        bool mesa;
    };
    static std::vector<Mapping> executableMappings() {
        std::vector<Mapping> mappings;
        std::ifstream maps("/proc/self/maps");
        std::string line;
        while (std::getline(maps, line)) {
            std::istringstream fields(line);
            std::string range, permissions, offset, device, inode, path;
            fields >> range >> permissions >> offset >> device >> inode;
            std::getline(fields >> std::ws, path);
            if (permissions.size() < 3 || permissions[2] != 'x') {
                continue;
            }
            const std::size_t dash = range.find('-');
            Mapping m{std::stoull(range.substr(0, dash), nullptr, 16),
                      std::stoull(range.substr(dash + 1), nullptr, 16), false};
            const bool anonymous = path.empty() || path[0] == '[';
            m.mesa = (anonymous && path != "[vdso]" && path != "[vsyscall]") ||
                     path.find("swrast_dri") != std::string::npos ||
                     path.find("libgallium") != std::string::npos ||
                     path.find("libLLVM") != std::string::npos ||
                     path.find("libglapi") != std::string::npos ||
                     path.find("libGLX_mesa") != std::string::npos;
            mappings.push_back(m);
        }
        return mappings;
    }
    static void record(int, siginfo_t*, void* context) {
        const std::size_t k = s_count.fetch_add(1, std::memory_order_relaxed);
        if (k < kCapacity) {
            s_samples[k] = static_cast<std::uintptr_t>(
                static_cast<ucontext_t*>(context)->uc_mcontext.gregs[REG_RIP]);
        }
    }
    static constexpr std::size_t kCapacity = 1 << 20;
    static inline std::uintptr_t s_samples[kCapacity];
    static inline std::atomic<std::size_t> s_count{0};
    struct sigaction m_previous {};
    timer_t m_timer{};
    bool m_armed = false;
};

// One drag on `target`: a press at `from`, then per iteration a move to `from` plus one or two
// times `step`, and a release after the last. Each mouse event is followed by the repaints it
// queued (the 3D view, the graphs, the panels) and a glFinish(). Counters, per mouse event, of
// the GUI thread's processor time in ms:
//   gui_ms     its own work: the edit, the current frame's evaluation, the 3D scene's geometry,
//              the other views' painting, VTK's and Qt's work for OpenGL — everything but Mesa's
//              software rasteriser (GuiThreadSampler; the target: ≤ 8 ms at n = 161);
//   mesa_ms    Mesa's software rasteriser on the GUI thread (the 3D view's drawing and Qt's
//              composition of the window), which a GPU takes over;
//   cpu_ms     both: all of the GUI thread's processor time;
//   event_ms   of which the mouse event itself (up to the repaints);
//   render_ms  of which the 3D view's paintGL(): VTK and the OpenGL driver;
//   renders    how often the 3D view was drawn (1: every event's frame was shown);
//   samples    how many of the sampler's samples the split of gui_ms and mesa_ms rests on;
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
    GuiThreadSampler sampler;
    const int rendersBefore = view->renderCount();
    for (auto _ : state) {
        const QPointF to = from + (1 + moves++ % 2) * step;
        const double started = threadCpuNs();
        const double renderBefore = view->renderThreadNanoseconds();
        sendMouse(target, QEvent::MouseMove, to, Qt::NoButton, Qt::LeftButton, modifiers);
        eventNs += threadCpuNs() - started;
        // The frame of this event from the worker, and the views' refresh it triggers (in the
        // app the event loop delivers it): every event's frame is shown, none is skipped.
        bench.document.waitForCurrentFrame();
        bench.paintQueuedAndFinish();
        totalNs += threadCpuNs() - started;
        renderNs += view->renderThreadNanoseconds() - renderBefore;
    }
    const double mesaShare = sampler.mesaShare();
    const auto samples = static_cast<double>(sampler.samples());
    sendMouse(target, QEvent::MouseButtonRelease, from, Qt::LeftButton, Qt::NoButton, modifiers);
    const double events = std::max<double>(1.0, static_cast<double>(state.iterations()));
    state.counters["gui_ms"] = totalNs * (1.0 - mesaShare) * 1e-6 / events;
    state.counters["mesa_ms"] = totalNs * mesaShare * 1e-6 / events;
    state.counters["cpu_ms"] = totalNs * 1e-6 / events;
    state.counters["samples"] = samples;
    state.counters["event_ms"] = eventNs * 1e-6 / events;
    state.counters["render_ms"] = renderNs * 1e-6 / events;
    state.counters["renders"] = (view->renderCount() - rendersBefore) / events;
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
    QWidget* chart = graphs->plot(ParameterGraphs::Profile::FoldAngle);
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
        bench.paintQueuedAndFinish();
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
