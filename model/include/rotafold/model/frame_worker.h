#pragma once
// The current frame's evaluation on a thread of its own, for a drag: the GUI thread hands it the
// project as the last mouse event left it and goes on with its events; the result comes back
// to the GUI thread. A request that arrives while one is evaluated replaces any that waits
// (only the latest edit is worth showing), so a fast drag costs one evaluation per finished
// one. QtCore only.

#include <QObject>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "rotafold/motion.h"
#include "rotafold/project.h"
#include "rotafold/segment_builder.h"

namespace rotafold::model {

class FrameWorker : public QObject {
    Q_OBJECT

public:
    // What to evaluate: frame `frame` of `project` at revision `revision` of the document, with
    // `builder` (the project's pattern at `options.sampling`) standing in for a new one.
    struct Request {
        Project project;
        MotionEvaluationOptions options;
        std::unique_ptr<SegmentBuilder> builder;
        int frame = 0;
        quint64 revision = 0;
    };
    // What came out: the frame's result, or the message of the error it threw.
    struct Outcome {
        int frame = 0;
        quint64 revision = 0;
        std::unique_ptr<FrameResult> result;
        std::string error;
    };
    // `deliver` receives each finished evaluation on the GUI thread (the one this object lives
    // in), from its event loop or from waitUntilIdle().
    explicit FrameWorker(std::function<void(Outcome)> deliver, QObject* parent = nullptr);
    ~FrameWorker() override;  // the running evaluation finishes, a waiting one is dropped

    void request(Request request);
    // Whether the evaluation of (revision, frame) waits or runs.
    bool busyWith(quint64 revision, int frame) const;
    bool busy() const;
    // Blocks until nothing waits or runs, then delivers what finished (before returning).
    void waitUntilIdle();

private:
    void run();
    void deliverFinished();

    std::function<void(Outcome)> m_deliver;
    mutable std::mutex m_mutex;
    std::condition_variable m_wake;  // a request, or the end
    std::condition_variable m_idle;  // nothing waits or runs any more
    std::optional<Request> m_waiting;
    bool m_running = false;
    quint64 m_runningRevision = 0;
    int m_runningFrame = -1;
    std::optional<Outcome> m_finished;  // the latest finished, not delivered yet
    bool m_stop = false;
    std::thread m_thread;
};

}  // namespace rotafold::model
