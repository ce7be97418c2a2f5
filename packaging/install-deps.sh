#!/usr/bin/env bash
# Installs, from Debian 12's own archive, every package Rotafold needs to build, test and run.
# Idempotent: only packages that are missing are installed; run as root (or it re-runs itself
# under sudo when available). Safe to run on every build.
set -euo pipefail

# package            why
PACKAGES=(
  build-essential      # g++ 12 and make: the C++20 compiler
  cmake                # the build system (>= 3.24 for presets)
  ninja-build          # fast parallel builds on 2 cores
  pkg-config           # lets CMake find a few C libraries
  qt6-base-dev         # Qt 6.4 Core/Gui/Widgets/OpenGL/OpenGLWidgets/Test: document model and GUI
  libqt6opengl6-dev    # the Qt6::OpenGLWidgets CMake package sits beside it
  qt6-charts-dev       # QtCharts: parameter graphs and metrics chart
  libgl-dev            # OpenGL headers for the VTK bridge
  libvtk9-dev          # VTK 9.1: the 3D viewport (its Qt5 module is never linked)
  libeigen3-dev        # Eigen 3.4: vectors, frames, Kabsch fits
  libnlopt-cxx-dev     # nlopt 2.7 C++ API: pose optimisation
  nlohmann-json3-dev   # JSON for the project file and FOLD export
  libgif-dev           # giflib: animated GIF export
  libavformat-dev      # FFmpeg's libraries: video export (and reading it back in the tests)
  libavcodec-dev
  libswscale-dev
  libavutil-dev
  libx11-dev           # the offscreen renderer checks that an X display can be opened
  libgtest-dev         # GoogleTest: unit tests
  libgmock-dev         # GoogleMock, shipped with GoogleTest's CMake package
  libbenchmark-dev     # Google Benchmark: speed targets
  xvfb                 # a virtual X server: GUI and rendering tests run headless
  xauth                # needed by xvfb-run
  libgl1-mesa-dri      # Mesa llvmpipe: software OpenGL under Xvfb
  qt6-qpa-plugins      # the xcb platform plugin that the GUI uses under X11/Xvfb
  fonts-dejavu-core    # a font for the GUI when the machine has none
  dpkg-dev             # dpkg-shlibdeps: the .deb's dependencies, derived by CPack
  file                 # CPack's strip step and the packaging test look at the binaries
  desktop-file-utils   # desktop-file-validate: the packaging test checks the desktop entry
  appstream            # appstreamcli: the packaging test validates the AppStream metadata
  lintian              # Debian's package checker: the packaging test wants no errors or warnings
  man-db               # man: the packaging test renders the manual pages
  clang                # clang 14: the libFuzzer targets (tests/fuzz, the fuzz preset)
  libclang-rt-14-dev   # libFuzzer and clang's sanitizer runtimes
  nodejs               # node: the tests run other tools' checkers of our files (tests/js)
)

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then exec sudo "$0" "$@"; fi
  echo "install-deps.sh: run as root (it installs Debian packages)" >&2
  exit 1
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [ "$status" = "install ok installed" ] || missing+=("$pkg")
done

# Debian's npm, unless a node that brings its own (NodeSource's) is installed.
if ! command -v npm >/dev/null 2>&1; then
  missing+=(npm)
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps.sh: all ${#PACKAGES[@]} packages are already installed"
else
  echo "install-deps.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The checkers other tools ship, from the npm registry at the versions package-lock.json pins:
# the Khronos glTF validator and rabbit-ear (a FOLD reader and validator). Reinstalled when the
# lock file is newer than what is installed.
checks="$(cd "$(dirname "$0")/.." && pwd)/tests/js"
if [ ! -d "$checks/node_modules" ] || [ "$checks/package-lock.json" -nt "$checks/node_modules" ]; then
  echo "install-deps.sh: installing the export checkers in tests/js (npm ci)"
  (cd "$checks" && npm ci --no-audit --no-fund --loglevel=error)
  touch "$checks/node_modules"
fi
