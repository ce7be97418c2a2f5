#!/usr/bin/env bash
# Renders the application icon's PNG sizes (freedesktop hicolor theme) from the scalable SVG.
# The PNGs are committed, so a build needs no SVG renderer; run this after editing the SVG.
# Needs rsvg-convert (Debian package librsvg2-bin).
set -euo pipefail
cd "$(dirname "$0")"
command -v rsvg-convert >/dev/null || {
  echo "render-icons.sh: needs rsvg-convert: apt-get install librsvg2-bin" >&2
  exit 1
}
for size in 16 24 32 48 64 128 256 512; do
  rsvg-convert -w "$size" -h "$size" org.rotafold.Rotafold.svg -o "png/${size}x${size}.png"
done
