// rotafold: the desktop application. Checks for a display before Qt tries to open one.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QCommandLineParser>
#include <QDeadlineTimer>
#include <QDialog>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QIcon>
#include <QLocale>
#include <QMessageBox>
#include <QScrollArea>
#include <QSettings>
#include <QTimer>
#include <QWindow>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "gui_spec.h"
#include "rotafold/model/document.h"
#include "rotafold/ui/export_dialog.h"
#include "rotafold/ui/main_window.h"
#include "rotafold/ui/viewport_3d.h"

namespace {

// Qt aborts with a terse message when there is no display; say what to do instead.
bool haveDisplay() {
    const char* platform = std::getenv("QT_QPA_PLATFORM");
    if (platform && std::string_view(platform).starts_with("offscreen")) {
        std::fprintf(stderr,
                     "rotafold: QT_QPA_PLATFORM=offscreen cannot show the OpenGL 3D view; unset it "
                     "and run under a desktop session or xvfb-run.\n");
        return false;
    }
    const char* x11 = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((x11 && *x11) || (wayland && *wayland)) {
        return true;
    }
    std::fprintf(stderr,
                 "rotafold: no display found (neither DISPLAY nor WAYLAND_DISPLAY is set).\n"
                 "Run it in a desktop session, or under a virtual display: xvfb-run -a rotafold "
                 "FILE.\nFor headless work use rotafold-cli (info, evaluate, export).\n");
    return false;
}

// --help and --version must work without a display.
bool asksForHelpOrVersion(int argc, char** argv) {
    for (int k = 1; k < argc; ++k) {
        const std::string_view a = argv[k];
        if (a == "-h" || a == "--help" || a == "--help-all" || a == "-v" || a == "--version") {
            return true;
        }
    }
    return false;
}

void describeApplication() {
    QCoreApplication::setApplicationName("Rotafold");
    QCoreApplication::setOrganizationName("Rotafold");
    QCoreApplication::setApplicationVersion(ROTAFOLD_VERSION);
}

// The window and task-bar icon, and the desktop entry the desktop matches the windows to
// (packaging/linux/).
void identifyOnTheDesktop(QApplication& app) {
    QIcon icon;
    for (int size : {16, 32, 48, 64, 128, 256}) {
        icon.addFile(QString(":/icons/rotafold-%1.png").arg(size), QSize(size, size));
    }
    app.setWindowIcon(icon);
    QGuiApplication::setDesktopFileName("org.rotafold.Rotafold");
}

// A QCommandLineOption from the option table (gui_spec.cpp): its names without the dashes, its
// help as a sentence.
QCommandLineOption commandLineOption(rotafold::app::GuiOption which) {
    const rotafold::app::OptionSpec& option = rotafold::app::spec(which);
    QStringList names;
    if (!option.alias.empty()) {
        names << QString::fromUtf8(option.alias.substr(1));
    }
    names << QString::fromUtf8(option.name.substr(2));
    QString help = QString::fromUtf8(option.help);
    help[0] = help[0].toUpper();
    return QCommandLineOption(names, help + '.', QString::fromUtf8(option.argument));
}

struct Arguments {
    QCommandLineParser parser;
    QCommandLineOption keyFrame = commandLineOption(rotafold::app::GuiOption::KeyFrame);
    QCommandLineOption frame = commandLineOption(rotafold::app::GuiOption::Frame);
    QCommandLineOption screenshots = commandLineOption(rotafold::app::GuiOption::Screenshots);
    QCommandLineOption firstFrame =
        commandLineOption(rotafold::app::GuiOption::QuitAfterFirstFrame);
    Arguments() {
        parser.setApplicationDescription(
            "Folding motion of rotationally symmetric curved-crease origami.");
        parser.addHelpOption();
        parser.addVersionOption();
        parser.addPositionalArgument("file",
                                     "A Rotafold project (.rfold); default: the bundled example.");
        parser.addOption(keyFrame);
        parser.addOption(frame);
        parser.addOption(screenshots);
        parser.addOption(firstFrame);
    }
};

// Pictures for the documentation: the whole window and each dock, once the motion is evaluated.
int saveScreenshots(rotafold::ui::MainWindow& window, rotafold::model::Document& document,
                    const QString& folder) {
    if (!QDir().mkpath(folder)) {
        std::fprintf(stderr, "rotafold: cannot create %s\n", qPrintable(folder));
        return 1;
    }
    auto processEventsFor = [](int milliseconds) {
        const QDeadlineTimer deadline(milliseconds);
        while (!deadline.hasExpired()) {
            QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
        }
    };
    const QDeadlineTimer exposed(10000);
    while (!(window.windowHandle() && window.windowHandle()->isExposed()) &&
           !exposed.hasExpired()) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    }
    document.waitForMotionEvaluation();
    processEventsFor(500);
    bool ok = window.grab().save(folder + "/workbench.png");
    for (QDockWidget* dock : window.docks()) {
        if (dock->isVisible()) {
            QString name = dock->objectName();
            name.remove("Dock");
            // A scrolled pane (the control panel) is shown whole, not just its visible part.
            const auto* scroll = dock->findChild<QScrollArea*>();
            const QPixmap picture =
                scroll && scroll->widget() ? scroll->widget()->grab() : dock->grab();
            ok = picture.save(folder + "/pane-" + name.toLower() + ".png") && ok;
        }
    }
    // File ▸ Export… as it opens for a printed crease pattern.
    rotafold::ui::ExportDialog dialog(
        QDir::homePath(), QFileInfo(document.displayName()).completeBaseName(), &window);
    rotafold::ui::ExportRequest print;
    print.kind = rotafold::ui::ExportRequest::Kind::CreasePattern;
    print.rulings = true;
    dialog.setRequest(print);
    dialog.show();
    processEventsFor(200);
    ok = dialog.grab().save(folder + "/export-dialog.png") && ok;
    // … and for the whole motion as one sheet's glTF animation.
    rotafold::ui::ExportRequest sheet;
    sheet.kind = rotafold::ui::ExportRequest::Kind::Mesh;
    sheet.frames = rotafold::ui::ExportRequest::Frames::All;
    sheet.path = QDir(QDir::homePath()).filePath("origami-sphere-6.glb");
    dialog.setRequest(sheet);
    processEventsFor(200);
    ok = dialog.grab().save(folder + "/export-dialog-sheet.png") && ok;
    dialog.hide();
    // Motion ▸ Generate Motion…'s dialog as it opens (modal: grabbed from a timer, then
    // cancelled, so nothing is generated).
    bool generationShown = false;
    QTimer::singleShot(300, [&] {
        if (auto* modal = qobject_cast<QDialog*>(QApplication::activeModalWidget())) {
            generationShown = modal->grab().save(folder + "/generate-motion-dialog.png");
            modal->reject();
        }
    });
    window.actions().generateMotion->trigger();
    ok = generationShown && ok;
    if (!ok) {
        std::fprintf(stderr, "rotafold: could not write the pictures into %s\n",
                     qPrintable(folder));
    }
    document.undoStack()->setClean();
    return ok ? 0 : 1;
}

// Start-up timing (bench/gui_bench.cpp, coldStartToFirstFrame): quits once the 3D view has put
// the segments on screen, printing the time since main() began.
int quitAfterFirstFrame(rotafold::ui::MainWindow& window, const QElapsedTimer& sinceStart) {
    rotafold::ui::Viewport3D* view = window.viewport();
    QObject::connect(view, &QOpenGLWidget::frameSwapped, view, [view, &sinceStart] {
        static bool reported = false;  // more frames may be swapped before the loop exits
        if (view->shownCopyCount() > 0 && !reported) {
            reported = true;
            std::printf("first frame after %.1f ms\n", sinceStart.nsecsElapsed() * 1e-6);
            std::fflush(stdout);
            QCoreApplication::exit(0);
        }
    });
    QTimer::singleShot(30000, [] {
        std::fprintf(stderr, "rotafold: no frame was shown within 30 s\n");
        QCoreApplication::exit(1);
    });
    return QApplication::exec();
}

}  // namespace

int main(int argc, char** argv) {
    QElapsedTimer sinceStart;
    sinceStart.start();
    if (asksForHelpOrVersion(argc, argv)) {
        QCoreApplication app(argc, argv);
        describeApplication();
        Arguments arguments;
        arguments.parser.process(app);  // prints and exits
        return 0;
    }
    if (!haveDisplay()) {
        return 1;
    }
    // VTK's OpenGL2 backend needs a 3.2 core context; set it before the application exists.
    rotafold::ui::setDefaultSurfaceFormat();

    QApplication app(argc, argv);
    describeApplication();
    identifyOnTheDesktop(app);
    Arguments arguments;
    arguments.parser.process(app);

    rotafold::model::Document document;
    rotafold::ui::MainWindow window(&document);
    const QStringList files = arguments.parser.positionalArguments();
    const bool opened = !files.isEmpty() && window.openFile(files.first());
    if (!opened && !window.newFromExample()) {
        return 1;
    }
    if (arguments.parser.isSet(arguments.keyFrame)) {
        const QString wanted = arguments.parser.value(arguments.keyFrame);
        for (int k = 0; k < document.keyFrameCount(); ++k) {
            if (QString::number(k) == wanted ||
                QString::fromStdString(document.project().keyFrames[k].name) == wanted) {
                window.keyFrameSelector()->setCurrentIndex(k);
            }
        }
    }
    if (arguments.parser.isSet(arguments.frame)) {
        bool ok = false;
        const int frame = arguments.parser.value(arguments.frame).toInt(&ok);
        if (!ok || frame < 0 || frame >= document.frameCount()) {
            std::fprintf(stderr, "rotafold: --frame must be a frame number from 0 to %d\n",
                         document.frameCount() - 1);
            return 2;
        }
        document.setCurrentFrame(frame);
    }
    window.show();
    if (arguments.parser.isSet(arguments.screenshots)) {
        return saveScreenshots(window, document, arguments.parser.value(arguments.screenshots));
    }
    if (arguments.parser.isSet(arguments.firstFrame)) {
        return quitAfterFirstFrame(window, sinceStart);
    }
    // Unsaved work is autosaved (setting "autosave/intervalSeconds", 0 switches it off); work a
    // crashed session left behind is offered back.
    document.setAutosaveInterval(QSettings().value("autosave/intervalSeconds", 60).toInt());
    for (const rotafold::model::RecoveryFile& recovery :
         rotafold::model::Document::findRecoveryFiles(document.recoveryDirectory())) {
        const QString original = recovery.originalPath.isEmpty()
                                     ? QObject::tr("an untitled project")
                                     : recovery.originalPath;
        const auto answer = QMessageBox::question(
            &window, QObject::tr("Recover unsaved work"),
            QObject::tr("Rotafold did not exit cleanly. Unsaved work on %1 was autosaved at %2.\n"
                        "Restore it?")
                .arg(original, QLocale().toString(recovery.savedAt.toLocalTime())),
            QMessageBox::Yes | QMessageBox::No | QMessageBox::Discard, QMessageBox::Yes);
        if (answer == QMessageBox::Yes) {
            try {
                document.restore(recovery);
                break;
            } catch (const std::exception& error) {
                QMessageBox::warning(&window, QObject::tr("Recover unsaved work"),
                                     QObject::tr("The recovery file could not be read: %1")
                                         .arg(QString::fromUtf8(error.what())));
            }
        } else if (answer == QMessageBox::Discard) {
            rotafold::model::Document::discardRecoveryFile(recovery);
        }
    }
    return QApplication::exec();
}
