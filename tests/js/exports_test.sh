#!/usr/bin/env bash
# Rotafold's FOLD and glTF exports judged by other tools' code under node (check_exports.mjs):
# rabbit-ear reads and validates every frame of the one-sheet and the per-piece FOLD files, the
# Khronos glTF validator the one-sheet animations (GLB with all 120 frames, .gltf of the key
# frames without crease lines). Usage: exports_test.sh ROTAFOLD-CLI PROJECT.rfold
set -euo pipefail
cli=$1
project=$2
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -d "$here/node_modules/gltf-validator" ] || [ ! -d "$here/node_modules/rabbit-ear" ]; then
  echo "the checkers are not installed: run packaging/install-deps.sh (npm ci in tests/js)" >&2
  exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
check() { node "$here/check_exports.mjs" "$@"; }

"$cli" export "$project" --frames keys -o "$out/sheet.fold"
check fold "$out/sheet.fold" --sheet
"$cli" export "$project" --frames keys --mesh pieces -o "$out/pieces.fold"
check fold "$out/pieces.fold"
"$cli" export "$project" --all-frames -o "$out/motion.glb"
check gltf "$out/motion.glb" 120
"$cli" export "$project" --frames keys --no-crease-lines -o "$out/keys.gltf"
check gltf "$out/keys.gltf" 8
