#pragma once
// Long work off the GUI thread (optimise all, high-sampling evaluation, export): one task at a
// time, with progress and Cancel in the status bar. The work gets a snapshot of what it needs and
// never touches the document; its result is applied on the GUI thread when it finishes.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <atomic>
#include <functional>
#include <thread>

class QLabel;
class QProgressBar;
class QPushButton;
class QStatusBar;

namespace rotafold::ui {

class BackgroundTask : public QObject {
    Q_OBJECT

public:
    using Progress = std::function<void(int done, int total)>;
    // Runs on the worker thread; throws rotafold::Error to fail with a message.
    using Work = std::function<void(const std::atomic<bool>& cancel, const Progress& progress)>;
    // Runs on the GUI thread afterwards: cancelled, or the error message (empty on success).
    using Done = std::function<void(bool cancelled, const QString& error)>;

    // The progress bar, its label and the Cancel button go into `statusBar` (hidden when idle).
    explicit BackgroundTask(QStatusBar* statusBar, QObject* parent = nullptr);
    ~BackgroundTask() override;  // cancels and waits

    // False (and nothing starts) while another task runs.
    bool start(const QString& title, Work work, Done done);
    void cancel();
    bool running() const { return m_worker.joinable(); }
    // Blocks, processing events, until the task finished (tests).
    bool wait(int timeoutMilliseconds = 60000);
    QPushButton* cancelButton() const { return m_cancelButton; }

signals:
    // At most ten times a second, and always for the last step.
    void progressChanged(int done, int total);
    void finished();

private:
    void showWidgets(bool visible);  // the label, the progress bar and Cancel
    void showProgress(int done, int total);
    void finish(bool cancelled, const QString& error);

    std::thread m_worker;
    std::atomic<bool> m_cancel{false};
    Done m_done;
    QString m_title;
    QElapsedTimer m_sinceUpdate;  // since the progress bar was last updated
    QLabel* m_label = nullptr;
    QProgressBar* m_bar = nullptr;
    QPushButton* m_cancelButton = nullptr;
};

}  // namespace rotafold::ui
