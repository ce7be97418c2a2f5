#!/usr/bin/env bash
# Installs what is missing, builds with strict warnings, and runs the whole test suite headless
# (the GUI tests under a virtual X server), then the core, model and CLI tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer. This is what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."

bash packaging/install-deps.sh
cmake --preset dev
cmake --build --preset dev
# The GUI and rendering tests need a display: xvfb-run provides one; Mesa llvmpipe renders.
xvfb-run -a -s "-screen 0 1280x800x24" ctest --preset dev

# The same tests without the GUI, built with ASan + UBSan: any finding fails the run.
cmake --preset asan
cmake --build --preset asan
ctest --preset asan
