#!/usr/bin/env bash
# The README's tiled-region picture (docs/img/region.png): recipes/region.yaml built tile
# by tile, shown in CesiumJS in headless Chromium. Run after scripts/setup.sh (it needs
# npm's cesium and Debian's chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
.venv/bin/vcm tiles run recipes/region.yaml --out "$work/region" >/dev/null
.venv/bin/vcm tiles serve "$work/region" --screenshot docs/img/region.png --size 1200x700
