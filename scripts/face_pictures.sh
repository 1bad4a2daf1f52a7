#!/usr/bin/env bash
# The README's face pictures: the expression sheet (docs/img/face_sheet.png) and a
# talking head saying a frightened message (docs/img/face_talk.gif): its brows, eyes
# and mouth move with the fear as it speaks.
# Run after scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
.venv/bin/vcm face sheet -o docs/img/face_sheet.png
.venv/bin/vcm face animate --text "Wow, you are here! I was so scared you got lost." \
  -o "$work/talk.glb" --video docs/img/face_talk.gif
