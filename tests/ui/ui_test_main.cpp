// GUI tests need a QApplication with the OpenGL format VTK expects; they run under xvfb-run.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSurfaceFormat>
#include <cstdlib>

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
        // Listing tests (ctest discovery) needs no display; running them does.
        if (::testing::GTEST_FLAG(list_tests)) {
            return RUN_ALL_TESTS();
        }
        std::fprintf(stderr, "the GUI tests need a display: run them under xvfb-run\n");
        return 1;
    }
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
    format.setAlphaBufferSize(8);
    format.setDepthBufferSize(24);
    format.setSamples(0);
    QSurfaceFormat::setDefaultFormat(format);
    QApplication app(argc, argv);
    return RUN_ALL_TESTS();
}
