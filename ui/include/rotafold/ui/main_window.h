#pragma once
// The main window: menus, the key-frame selector and the dockable 3D view. It observes the
// Document and never changes the project behind its back.

#include <QMainWindow>

class QAction;
class QComboBox;
class QDockWidget;
class QLabel;

namespace rotafold::model {
class Document;
}

namespace rotafold::ui {

class Viewport3D;

class MainWindow : public QMainWindow {
    Q_OBJECT

public:
    explicit MainWindow(model::Document* document, QWidget* parent = nullptr);

    Viewport3D* viewport() const { return m_viewport; }
    QDockWidget* viewportDock() const { return m_viewportDock; }
    QComboBox* keyFrameSelector() const { return m_keyFrameSelector; }
    QAction* gapColoursAction() const { return m_gapColoursAction; }

    // Opens a project; on failure shows the error and keeps the current project. Returns success.
    bool openFile(const QString& path);
    // Loads the bundled origami-sphere example as a new, untitled project.
    bool newFromExample();

protected:
    // Saves the window geometry and the dock layout for the next session.
    void closeEvent(QCloseEvent* event) override;

private:
    void createActions();
    void refreshKeyFrames();
    void showCurrentFrame();
    void frameWholeMotion();
    void updateTitle();
    // Saves to the document's file (asking for one when it has none, or when `askForPath`);
    // false when the user cancelled or the save failed (the error is shown).
    bool saveProject(bool askForPath);
    void showError(const QString& what, const QString& detail);

    model::Document* m_document;
    Viewport3D* m_viewport = nullptr;
    QDockWidget* m_viewportDock = nullptr;
    QComboBox* m_keyFrameSelector = nullptr;
    QLabel* m_metrics = nullptr;
    QAction* m_gapColoursAction = nullptr;
};

}  // namespace rotafold::ui
