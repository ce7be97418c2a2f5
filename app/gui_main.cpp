// rotafold: the desktop application. Checks for a display before Qt tries to open one.
#include <QApplication>
#include <QSurfaceFormat>
#include <cstdio>
#include <cstdlib>

#include "rotafold/model/document.h"
#include "rotafold/ui/main_window.h"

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

}  // namespace

int main(int argc, char** argv) {
    if (!haveDisplay()) {
        return 1;
    }
    // VTK's OpenGL2 backend needs a 3.2 core context; set it before the application exists.
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
    format.setRedBufferSize(8);
    format.setGreenBufferSize(8);
    format.setBlueBufferSize(8);
    format.setAlphaBufferSize(8);
    format.setDepthBufferSize(24);
    format.setSamples(0);
    QSurfaceFormat::setDefaultFormat(format);

    QApplication app(argc, argv);
    QApplication::setApplicationName("Rotafold");
    QApplication::setOrganizationName("Rotafold");
    QApplication::setApplicationVersion(ROTAFOLD_VERSION);

    rotafold::model::Document document;
    rotafold::ui::MainWindow window(&document);
    const QStringList arguments = QApplication::arguments();
    const bool opened = arguments.size() > 1 ? window.openFile(arguments.at(1)) : false;
    if (!opened && !window.newFromExample()) {
        return 1;
    }
    window.show();
    return QApplication::exec();
}
