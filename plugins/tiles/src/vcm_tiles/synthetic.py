"""A synthetic region as a shapefile: towns of rectangular footprints of many sizes,
dense at their centres and sparse at their edges, with heights: what the tests and the
benchmark tile when the real extracts are too small."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import shapefile

#: UTM zone 32N: the region lies around 8.5 E, 47.2 N (the Swiss midlands).
CRS_EPSG = 32632
CENTRE_EN = (464_000.0, 5_227_000.0)
_PRJ = ('PROJCS["WGS 84 / UTM zone 32N",GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,'
        '298.257223563]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],'
        'PARAMETER["latitude_of_origin",0],PARAMETER["central_meridian",9],PARAMETER["scale_factor",0.9996],'
        'PARAMETER["false_easting",500000],PARAMETER["false_northing",0],UNIT["metre",1]]')


def footprints(count: int, seed: int = 1, towns: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``count`` rectangles (k, 4, 2) in UTM metres, in towns about 1 km apart, and their heights."""
    rng = np.random.default_rng(seed)
    towns = towns or max(1, count // 2500)
    side = int(np.ceil(np.sqrt(towns)))
    town = rng.integers(0, towns, count)
    centres = np.column_stack([town % side, town // side]).astype(np.float64) * 1200.0
    centres += np.asarray(CENTRE_EN) - side * 600.0
    spread = rng.gamma(2.0, 90.0, count)  # dense cores, sparse edges
    angle = rng.uniform(0, 2 * np.pi, count)
    at = centres + np.column_stack([np.cos(angle), np.sin(angle)]) * spread[:, None]
    width, depth = rng.uniform(6, 22, count), rng.uniform(6, 18, count)
    turn = rng.uniform(0, np.pi / 2, count)
    corners = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])
    local = corners[None] * np.column_stack([width, depth])[:, None, :]
    c, s = np.cos(turn)[:, None], np.sin(turn)[:, None]
    rings = np.stack([local[..., 0] * c - local[..., 1] * s, local[..., 0] * s + local[..., 1] * c], axis=-1)
    heights = np.round(rng.choice([4.0, 7.0, 10.0, 14.0, 22.0, 40.0], count, p=[.2, .3, .25, .15, .08, .02])
                       * rng.uniform(0.8, 1.2, count), 2)
    return rings + at[:, None, :], heights


def write_region(path: Path, count: int, seed: int = 1) -> Path:
    """Write ``count`` buildings to the shapefile ``path`` (with .shx, .dbf and .prj)."""
    rings, heights = footprints(count, seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    with shapefile.Writer(str(path), shapeType=shapefile.POLYGON) as w:
        w.field("bid", "N", 10, 0)
        w.field("height", "N", 8, 2)
        for i, (ring, h) in enumerate(zip(rings, heights)):
            closed = ring[::-1].tolist()  # clockwise: a shapefile's exterior
            w.poly([closed + [closed[0]]])
            w.record(i + 1, float(h))
    path.with_suffix(".prj").write_text(_PRJ)
    return path
