#!/usr/bin/env bash
# Installs what is missing, builds the Qt-free core alone and runs its tests, builds everything
# with strict warnings and runs the whole test suite headless (the GUI tests under a virtual X
# server), then the same tests again (but the slow acceptance
# label) under AddressSanitizer + UndefinedBehaviorSanitizer, then the libFuzzer targets for a
# bounded time.
# This is what CI runs (.ci/run); docs/dev/TESTING.md describes each part.
set -euo pipefail
cd "$(dirname "$0")/.."

bash packaging/install-deps.sh

# The Qt-free core alone (ROTAFOLD_CORE_ONLY), configured with Qt and VTK hidden from CMake: it
# must build and pass its tests without them.
cmake --preset core
cmake --build --preset core
ctest --preset core

cmake --preset dev
cmake --build --preset dev
# The GUI and rendering tests need a display: xvfb-run provides one; Mesa llvmpipe renders.
xvfb-run -a -s "-screen 0 1280x800x24" ctest --preset dev

# The same tests built with ASan + UBSan, the GUI ones again under Xvfb: any finding fails the run.
cmake --preset asan
cmake --build --preset asan
xvfb-run -a -s "-screen 0 1280x800x24" ctest --preset asan

# The project reader and the FOLD importer under libFuzzer (clang, ASan + UBSan), each for
# ROTAFOLD_FUZZ_SECONDS (60 s) from its corpus; a crash fails the run and leaves its input.
cmake --preset fuzz
cmake --build --preset fuzz
ctest --preset fuzz
