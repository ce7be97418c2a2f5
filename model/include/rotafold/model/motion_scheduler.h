#pragma once
// The background evaluation of every frame of the document's motion: one worker thread at a time
// on a copy of the project, restarted after each change (the running one is cancelled and the
// next starts when it has stopped), held back while a gesture lasts so that a drag has the
// machine for its live frame. Results belong to a revision of the project: they count only when
// no change came after the one they were started for. QtCore only.

#include <QObject>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "rotafold/motion.h"
#include "rotafold/project.h"

namespace rotafold::model {

class MotionScheduler : public QObject {
    Q_OBJECT

public:
    struct Job {
        Project project;
        MotionEvaluationOptions options;
    };
    // `job` gives what to evaluate when a worker starts (nothing: no evaluation).
    explicit MotionScheduler(std::function<std::optional<Job>()> job, QObject* parent = nullptr);
    ~MotionScheduler() override;  // cancels and waits for the worker

    // The latest revision of the project: every change makes a new one.
    quint64 revision() const { return m_revision; }
    // A change of the project: a new revision, evaluated as soon as the worker is free.
    void changed();
    // The project was replaced: a new revision, and the old results are gone.
    void replaced();

    // The frames of the last finished evaluation, and whether they are the latest revision's.
    const std::vector<FrameResult>& frames() const { return m_frames; }
    bool current() const { return m_evaluatedRevision == m_revision; }
    bool running() const { return m_worker.joinable(); }

    // Off: nothing is evaluated (a running evaluation is cancelled); on again: the latest
    // revision is.
    void setEnabled(bool enabled);
    bool enabled() const { return m_enabled; }
    // While held (a gesture) no evaluation starts; the release starts the one that waited.
    void setHeld(bool held);
    void cancel();
    // Blocks (processing events) until the frames are the latest revision's, also while held.
    // Returns false on timeout or when switched off.
    bool waitUntilCurrent(int timeoutMilliseconds);

signals:
    void progress(int done, int total);
    // frames() now belongs to the latest revision.
    void ready();

private:
    void schedule();
    void start();
    void join();

    std::function<std::optional<Job>()> m_job;
    std::unique_ptr<MotionEvaluator> m_evaluator;
    std::vector<FrameResult> m_frames;
    std::thread m_worker;
    std::atomic<bool> m_cancel{false};
    bool m_enabled = true;
    bool m_held = false;
    bool m_pending = false;               // a change waits for the worker or the hold's end
    quint64 m_revision = 0;               // increases with every change of the project
    quint64 m_evaluatedRevision = ~0ull;  // the revision frames() belongs to
};

}  // namespace rotafold::model
