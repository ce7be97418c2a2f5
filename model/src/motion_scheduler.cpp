#include "rotafold/model/motion_scheduler.h"

#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QThread>

#include "rotafold/thread_priority.h"

namespace rotafold::model {

MotionScheduler::MotionScheduler(std::function<std::optional<Job>()> job, QObject* parent)
    : QObject(parent), m_job(std::move(job)) {}

MotionScheduler::~MotionScheduler() {
    cancel();
    join();
}

void MotionScheduler::changed() {
    ++m_revision;
    schedule();
}

void MotionScheduler::replaced() {
    cancel();
    m_frames.clear();
    ++m_revision;
    schedule();
}

void MotionScheduler::setEnabled(bool enabled) {
    m_enabled = enabled;
    if (!enabled) {
        cancel();
    } else {
        schedule();
    }
}

void MotionScheduler::setHeld(bool held) {
    m_held = held;
    if (!held && m_pending && !running()) {
        schedule();
    }
}

void MotionScheduler::cancel() {
    m_pending = false;
    m_cancel = true;
}

void MotionScheduler::join() {
    if (m_worker.joinable()) {
        m_worker.join();
    }
}

void MotionScheduler::schedule() {
    if (!m_enabled) {
        return;
    }
    if (running()) {
        // One worker at a time: stop the running one, start again when it has finished.
        m_cancel = true;
        m_pending = true;
        return;
    }
    if (m_held) {
        // A drag gets the whole machine for its live updates; the motion follows when it ends.
        m_pending = true;
        return;
    }
    start();
}

void MotionScheduler::start() {
    m_cancel = false;
    m_pending = false;
    std::optional<Job> job = m_job();
    if (!job) {
        return;
    }
    if (!m_evaluator) {
        m_evaluator = std::make_unique<MotionEvaluator>();
    }
    const quint64 revision = m_revision;
    m_worker = std::thread([this, job = std::move(*job), revision] {
        lowerThisThreadPriority();  // the GUI thread keeps its core while the motion is evaluated
        auto frames = std::make_shared<std::vector<FrameResult>>();
        bool finished = false;
        try {
            const MotionEvaluationReport report = m_evaluator->evaluate(
                job.project, job.options, &m_cancel, [this](int done, int total) {
                    QMetaObject::invokeMethod(
                        this, [this, done, total] { emit progress(done, total); },
                        Qt::QueuedConnection);
                });
            finished = !report.cancelled;
            if (finished) {
                *frames = m_evaluator->frames();
            }
        } catch (const std::exception&) {
            // A frame that cannot be evaluated: the current frame's own evaluation reports why.
        }
        QMetaObject::invokeMethod(
            this,
            [this, frames, finished, revision] {
                join();
                if (finished && revision == m_revision) {
                    m_frames = std::move(*frames);
                    m_evaluatedRevision = revision;
                    emit ready();
                }
                if (m_pending || (finished && revision != m_revision)) {
                    schedule();
                }
            },
            Qt::QueuedConnection);
    });
}

bool MotionScheduler::waitUntilCurrent(int timeoutMilliseconds) {
    if (!m_enabled) {
        return false;
    }
    const QDeadlineTimer deadline(timeoutMilliseconds);
    while (!current()) {
        if (deadline.hasExpired()) {
            return false;
        }
        if (!running() && (!m_pending || m_held)) {
            start();  // also while held: the caller asked to wait for it
        }
        QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
        QThread::msleep(1);
    }
    return true;
}

}  // namespace rotafold::model
