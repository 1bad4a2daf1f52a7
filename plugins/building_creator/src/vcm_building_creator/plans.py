"""Footprints from 2D CAD ground plans (DXF), through ezdxf."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from vcm_core.errors import InputError


def read_dxf_footprints(path: Path, layer: str | None = None) -> tuple[list[np.ndarray], float]:
    """Closed polylines (LWPOLYLINE, POLYLINE) of ``path``, on ``layer`` if given, in metres.

    Returns the outlines and the factor that turned drawing units into metres (from
    the drawing's ``$INSUNITS``; unitless drawings are taken as metres).
    """
    import ezdxf
    from ezdxf import units

    if not path.exists():
        raise InputError(f"{path}: ground plan not found")
    try:
        doc = ezdxf.readfile(str(path))
    except (OSError, ezdxf.DXFStructureError) as exc:
        raise InputError(f"{path}: not a readable DXF file: {exc}") from None
    code = int(doc.header.get("$INSUNITS", 0) or 0)
    scale = units.conversion_factor(code, units.M) if code else 1.0
    layers = sorted({e.dxf.layer for e in doc.modelspace() if e.dxftype() in ("LWPOLYLINE", "POLYLINE")})
    if layer is not None and layer not in layers:
        known = ", ".join(layers) or "(none)"
        raise InputError(f"{path}: no polylines on layer {layer!r}; layers with polylines: {known}")
    outlines = []
    for e in doc.modelspace():
        kind = e.dxftype()
        if kind not in ("LWPOLYLINE", "POLYLINE") or (layer is not None and e.dxf.layer != layer):
            continue
        closed = e.closed if kind == "LWPOLYLINE" else e.is_closed
        if not closed:
            continue
        pts = [(p[0], p[1]) for p in (e.get_points("xy") if kind == "LWPOLYLINE" else e.points())]
        ring = np.asarray(pts, dtype=np.float64) * scale
        if len(ring) > 1 and np.allclose(ring[0], ring[-1]):
            ring = ring[:-1]
        if len(ring) >= 3:
            x, y = ring[:, 0], ring[:, 1]
            area = 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
            outlines.append(ring if area > 0 else ring[::-1])
    if not outlines:
        raise InputError(f"{path}: no closed polylines{f' on layer {layer!r}' if layer else ''}")
    return outlines, scale
