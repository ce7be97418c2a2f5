#!/usr/bin/env bash
# Installs what is missing, builds the release configuration, and starts Rotafold on the bundled
# origami-sphere example (or on the project files given as arguments).
set -euo pipefail
cd "$(dirname "$0")/.."

bash packaging/install-deps.sh
cmake --preset release
cmake --build --preset release --target rotafold rotafold-cli
if [ $# -eq 0 ]; then
  set -- resources/examples/origami-sphere-6.rfold
fi
exec ./build/release/app/rotafold "$@"
