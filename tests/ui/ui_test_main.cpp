// GUI tests need a QApplication with the OpenGL format VTK expects; they run under xvfb-run.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <cstdio>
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
    // Settings (window layout, preferences) go to a test location, not the user's, and one of
    // this process's own: ctest runs the tests as parallel processes, and one that sets a
    // preference (editing/askBeforeNewKeyFrame) must not see another process rewrite the file.
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("RotafoldTests");
    const QTemporaryDir settings;
    if (!settings.isValid()) {
        std::fprintf(stderr, "cannot create a settings directory for the GUI tests\n");
        return 1;
    }
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings.path());
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings.path());
    return RUN_ALL_TESTS();
}
