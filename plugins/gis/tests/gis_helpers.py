"""Helpers for vcm-gis tests: footprints and GeoJSON made on the spot."""

from __future__ import annotations

import io
from pathlib import Path

from pyproj import Transformer

# A block in central London, British National Grid (EPSG:27700) metres.
BNG_ORIGIN = (530000.0, 180000.0)


def square(x: float, y: float, size: float) -> list[list[float]]:
    return [[x, y], [x + size, y], [x + size, y + size], [x, y + size], [x, y]]


def to_lonlat(ring, epsg=27700):
    t = Transformer.from_crs(epsg, 4326, always_xy=True)
    return [list(t.transform(x, y)) for x, y in ring]


def feature(ring, holes=(), **props):
    return {"type": "Feature", "properties": props,
            "geometry": {"type": "Polygon", "coordinates": [ring, *holes]}}


def run_recipe_text(tmp_path: Path, text: str, overrides=(), name="r.yaml", allow_empty=False):
    """Load and run a recipe; return (scene, report)."""
    from vcm_core.recipe import load_recipe
    from vcm_core.registry import Registry
    from vcm_core.run import run_recipe

    path = tmp_path / name
    path.write_text(text)
    registry = Registry()
    return run_recipe(load_recipe(path, registry, list(overrides)), registry, stream=io.StringIO(), tty=False,
                      allow_empty=allow_empty)


def counts_of(report) -> dict:
    out: dict = {}
    for _, _, counts, _ in report.entries:
        for k, v in counts.items():
            out[k] = out.get(k, 0) + v
    return out


def geojson_recipe(source: Path, extra: str = "", outputs: str = "") -> str:
    return (f"vcm: 1\nscene: {{name: t}}\nsteps:\n  - use: gis.buildings\n    with:\n"
            f"      source: {source}\n{extra}outputs:\n{outputs or '  []'}\n")



