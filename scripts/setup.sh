#!/usr/bin/env bash
# Install vcm (core and every plugin under plugins/) into .venv, the Node test tools,
# and the default recipe's sample data. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
[ -x .venv/bin/python ] || "$python" -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip setuptools wheel

editables=(-e ".[test]")
plugins=0
for plugin in plugins/*/; do
  if [ -f "$plugin/pyproject.toml" ]; then
    editables+=(-e "$plugin")
    plugins=$((plugins + 1))
  fi
done
echo "installing vcm-core and $plugins plugin(s) into .venv" >&2
.venv/bin/python -m pip install --quiet --disable-pip-version-check "${editables[@]}"
# Bytecode for the editable sources, as pip writes it for an installed package: where
# Python may not write it itself (PYTHONDONTWRITEBYTECODE), every command would compile
# the core and its plugins again at each start.
.venv/bin/python -m compileall -q vcm_core plugins/*/src >/dev/null
# The terrain mesher's machine code, which numba compiles once and caches beside its
# source (about half a minute), so that the first terrain recipe does not wait for it.
.venv/bin/python -m vcm_terrain.delatin

if command -v npm >/dev/null 2>&1; then
  echo "installing the Node tools (npm gltf-validator, three, @vladmandic/face-api, cesium, 3d-tiles-tools)" >&2
  npm install --silent
  # The chat's web page loads three.js from the chat server itself, copied in here.
  .venv/bin/python -m vcm_chat.vendor
else
  echo "npm not found: glTF validation tests will be skipped, and the chat page has no three.js" >&2
fi

.venv/bin/vcm gis fetch-sample
.venv/bin/vcm face fetch-assets
.venv/bin/vcm aerial render
