#include "rotafold/model/frame_worker.h"

#include <exception>

namespace rotafold::model {

FrameWorker::FrameWorker(std::function<void(Outcome)> deliver, QObject* parent)
    : QObject(parent), m_deliver(std::move(deliver)), m_thread([this] { run(); }) {}

FrameWorker::~FrameWorker() {
    {
        const std::lock_guard lock(m_mutex);
        m_stop = true;
        m_waiting.reset();
    }
    m_wake.notify_all();
    m_thread.join();
}

void FrameWorker::request(Request request) {
    {
        const std::lock_guard lock(m_mutex);
        m_waiting = std::move(request);
    }
    m_wake.notify_one();
}

bool FrameWorker::busyWith(quint64 revision, int frame) const {
    const std::lock_guard lock(m_mutex);
    return (m_waiting && m_waiting->revision == revision && m_waiting->frame == frame) ||
           (m_running && m_runningRevision == revision && m_runningFrame == frame);
}

bool FrameWorker::busy() const {
    const std::lock_guard lock(m_mutex);
    return m_waiting || m_running;
}

void FrameWorker::waitUntilIdle() {
    {
        std::unique_lock lock(m_mutex);
        m_idle.wait(lock, [this] { return !m_waiting && !m_running; });
    }
    deliverFinished();
}

void FrameWorker::deliverFinished() {
    std::optional<Outcome> outcome;
    {
        const std::lock_guard lock(m_mutex);
        outcome.swap(m_finished);
    }
    if (outcome) {
        m_deliver(std::move(*outcome));
    }
}

void FrameWorker::run() {
    MotionEvaluator evaluator;  // the worker's own: its buffers stay warm across a drag
    std::unique_lock lock(m_mutex);
    while (true) {
        m_wake.wait(lock, [this] { return m_stop || m_waiting; });
        if (m_stop) {
            return;
        }
        Request request = std::move(*m_waiting);
        m_waiting.reset();
        m_running = true;
        m_runningRevision = request.revision;
        m_runningFrame = request.frame;
        lock.unlock();

        Outcome outcome;
        outcome.frame = request.frame;
        outcome.revision = request.revision;
        try {
            request.options.onlyFrames = {request.frame};
            request.options.threads = 1;
            request.options.builder = request.builder.get();
            evaluator.evaluate(request.project, request.options);
            outcome.result = std::make_unique<FrameResult>(evaluator.frames()[request.frame]);
        } catch (const std::exception& error) {
            outcome.error = error.what();
            evaluator.clear();
        }

        lock.lock();
        m_running = false;
        m_finished = std::move(outcome);
        // Delivered from the GUI thread's event loop (a later waitUntilIdle() may take it first).
        QMetaObject::invokeMethod(
            this, [this] { deliverFinished(); }, Qt::QueuedConnection);
        if (!m_waiting) {
            m_idle.notify_all();
        }
    }
}

}  // namespace rotafold::model
