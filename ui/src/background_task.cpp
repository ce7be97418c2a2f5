#include "rotafold/ui/background_task.h"

#include <QCoreApplication>
#include <QEventLoop>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>
#include <QTimer>
#include <exception>

#include "rotafold/error.h"
#include "rotafold/thread_priority.h"

namespace rotafold::ui {

BackgroundTask::BackgroundTask(QStatusBar* statusBar, QObject* parent) : QObject(parent) {
    m_label = new QLabel;
    m_bar = new QProgressBar;
    m_bar->setObjectName("TaskProgress");
    m_bar->setMaximumWidth(220);
    m_bar->setTextVisible(true);
    m_cancelButton = new QPushButton(tr("Cancel"));
    m_cancelButton->setObjectName("TaskCancel");
    m_cancelButton->setToolTip(tr("Stop the running task (Esc); finished parts are kept"));
    m_cancelButton->setShortcut(QKeySequence(Qt::Key_Escape));
    connect(m_cancelButton, &QPushButton::clicked, this, &BackgroundTask::cancel);
    statusBar->addPermanentWidget(m_label);
    statusBar->addPermanentWidget(m_bar);
    statusBar->addPermanentWidget(m_cancelButton);
    showWidgets(false);
}

BackgroundTask::~BackgroundTask() {
    m_cancel = true;
    if (m_worker.joinable()) {
        m_worker.join();
    }
}

bool BackgroundTask::start(const QString& title, Work work, Done done) {
    if (running()) {
        return false;
    }
    m_cancel = false;
    m_done = std::move(done);
    m_title = title;
    m_label->setText(title);
    m_bar->setRange(0, 0);  // busy until the first progress report
    m_sinceUpdate.invalidate();
    showWidgets(true);
    m_cancelButton->setEnabled(true);
    m_worker = std::thread([this, work = std::move(work)] {
        lowerThisThreadPriority();  // and the threads the work starts: the GUI stays responsive
        QString error;
        try {
            work(m_cancel, [this](int finished, int total) {
                QMetaObject::invokeMethod(
                    this, [this, finished, total] { showProgress(finished, total); },
                    Qt::QueuedConnection);
            });
        } catch (const CancelledError&) {
            // m_cancel is set: reported as cancelled, not as an error
        } catch (const Error& e) {
            error = QString::fromStdString(e.what());
        } catch (const std::exception& e) {
            error = tr("internal error: %1").arg(QString::fromLocal8Bit(e.what()));
        }
        const bool cancelled = m_cancel.load();
        QMetaObject::invokeMethod(
            this, [this, cancelled, error] { finish(cancelled, error); }, Qt::QueuedConnection);
    });
    return true;
}

void BackgroundTask::cancel() {
    if (running()) {
        m_cancel = true;
        m_cancelButton->setEnabled(false);
        m_label->setText(tr("%1 — cancelling…").arg(m_title));
    }
}

bool BackgroundTask::wait(int timeoutMilliseconds) {
    if (running()) {
        // An event loop that sleeps until the task reports back (a polling loop would take a
        // core from the task).
        QEventLoop loop;
        connect(this, &BackgroundTask::finished, &loop, &QEventLoop::quit);
        QTimer::singleShot(timeoutMilliseconds, &loop, &QEventLoop::quit);
        loop.exec();
    }
    return !running();
}

void BackgroundTask::showWidgets(bool visible) {
    for (QWidget* w : std::initializer_list<QWidget*>{m_label, m_bar, m_cancelButton}) {
        w->setVisible(visible);
    }
}

void BackgroundTask::showProgress(int done, int total) {
    // Repainting the status bar recomposes the whole window (it holds an OpenGL view), which
    // costs milliseconds with software OpenGL: ten updates a second are enough for the eye.
    constexpr qint64 kUpdateInterval = 100;  // [ms]
    if (done < total && m_sinceUpdate.isValid() && m_sinceUpdate.elapsed() < kUpdateInterval) {
        return;
    }
    m_sinceUpdate.start();
    if (total > 0) {
        m_bar->setRange(0, total);
        m_bar->setValue(done);
        m_bar->setFormat(tr("%v of %m"));
    }
    emit progressChanged(done, total);
}

void BackgroundTask::finish(bool cancelled, const QString& error) {
    m_worker.join();
    showWidgets(false);
    Done done = std::move(m_done);
    m_done = nullptr;
    if (done) {
        done(cancelled, error);
    }
    emit finished();
}

}  // namespace rotafold::ui
