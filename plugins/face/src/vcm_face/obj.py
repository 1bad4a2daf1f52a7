"""A small Wavefront OBJ reader: positions and faces by group, fast enough for 20k-vertex heads."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vcm_core.errors import InputError


def read_obj(path: Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """``(vertices (n, 3) float64, {group: triangles (m, 3) int64})``; polygons are fanned.

    Faces before any ``g``/``o`` line go to group ``"default"``. Indices may be
    negative (relative) as the format allows; texture and normal indices are ignored.
    """
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror}") from None
    verts: list[str] = []
    groups: dict[str, list[list[int]]] = {}
    current = groups.setdefault("default", [])
    for lineno, line in enumerate(text.splitlines(), 1):
        if line.startswith("v "):
            verts.append(line[2:])
        elif line.startswith("f "):
            try:
                idx = [int(tok.split("/", 1)[0]) for tok in line[2:].split()]
            except ValueError:
                raise InputError(f"{path}:{lineno}: malformed face {line.strip()!r}") from None
            if len(idx) < 3:
                raise InputError(f"{path}:{lineno}: a face needs three vertices")
            n = len(verts)
            idx = [i - 1 if i > 0 else n + i for i in idx]
            current.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
        elif line.startswith(("g ", "o ")):
            current = groups.setdefault(line[2:].strip() or "default", [])
    try:
        vertices = np.array([row.split()[:3] for row in verts], dtype=np.float64).reshape(-1, 3)
    except ValueError:
        raise InputError(f"{path}: a vertex line does not hold three numbers") from None
    if not len(vertices):
        raise InputError(f"{path}: no vertices")
    out = {g: np.array(f, dtype=np.int64).reshape(-1, 3) for g, f in groups.items() if f}
    if not out:
        raise InputError(f"{path}: no faces")
    top = max(int(f.max()) for f in out.values())
    low = min(int(f.min()) for f in out.values())
    if top >= len(vertices) or low < 0:
        raise InputError(f"{path}: a face refers to a vertex that does not exist")
    return vertices, out
