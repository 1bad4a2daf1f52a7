"""A small synthetic region, built once per session on a local Dask cluster of two
workers, for the tests of the tiled run, its tileset and the browser."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from vcm_core.testing.gltf import read_glb
from vcm_tiles.region import RegionReport, run_region
from vcm_tiles.synthetic import write_region

RECIPE = """\
vcm: 1
scene: {{name: synthetic-region}}
tiling: {{max_buildings: {max_buildings}, margin_m: 25}}
steps:
  - use: gis.buildings
    with: {{source: region.shp, height_field: height}}
outputs:
  - {{format: geojson, path: buildings.geojson}}
"""


@dataclass
class Region:
    recipe: Path
    out: Path
    report: RegionReport

    @property
    def tileset(self) -> dict:
        return json.loads((self.out / "tileset.json").read_text())


def write_recipe(folder: Path, count: int, max_buildings: int, seed: int = 1) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    write_region(folder / "region.shp", count, seed)
    recipe = folder / "region.yaml"
    recipe.write_text(RECIPE.format(max_buildings=max_buildings))
    return recipe


@pytest.fixture(scope="session")
def region(tmp_path_factory) -> Region:
    folder = tmp_path_factory.mktemp("region")
    recipe = write_recipe(folder, 2500, 250)
    out = folder / "out"
    return Region(recipe, out, run_region(recipe, out, workers=2))


def property_names(path: Path) -> list[str]:
    """The ``name`` column of a content GLB's property table: its buildings."""
    doc, blob = read_glb(path.read_bytes())
    table = doc["extensions"]["EXT_structural_metadata"]["propertyTables"][0]
    column = table["properties"]["name"]
    views = doc["bufferViews"]

    def view(i: int) -> bytes:
        v = views[i]
        return blob[v.get("byteOffset", 0):v.get("byteOffset", 0) + v["byteLength"]]

    offsets = np.frombuffer(view(column["stringOffsets"]), dtype="<u4")
    text = view(column["values"])
    return [text[a:b].decode() for a, b in zip(offsets[:-1], offsets[1:])]


def tiles_of(tileset: dict) -> list[tuple[dict, list[dict]]]:
    """Every tile with its ancestors (root first)."""
    found = []

    def walk(tile: dict, above: list[dict]) -> None:
        found.append((tile, above))
        for child in tile.get("children", []):
            walk(child, [*above, tile])

    walk(tileset["root"], [])
    return found
