// GUI tests need a QApplication with the OpenGL format VTK expects; they run under xvfb-run.
#include <gtest/gtest.h>

#include <QApplication>
#include <QStandardPaths>
#include <cstdlib>

#include "rotafold/ui/viewport_3d.h"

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
    rotafold::ui::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    // Settings (window layout) go to a test location, not the user's.
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("RotafoldTests");
    return RUN_ALL_TESTS();
}
