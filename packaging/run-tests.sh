#!/usr/bin/env bash
# Installs what is missing, builds with strict warnings, and runs the whole test suite headless
# (the GUI tests under a virtual X server). This is what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."

bash packaging/install-deps.sh
cmake --preset dev
cmake --build --preset dev
# The GUI and rendering tests need a display: xvfb-run provides one; Mesa llvmpipe renders.
xvfb-run -a -s "-screen 0 1280x800x24" ctest --preset dev
