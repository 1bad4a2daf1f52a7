"""``tileset.json``: the quadtree as 3D Tiles 1.1, each tile placed on the globe.

Every tile carries its content in its own east-north-up frame; 3D Tiles composes a
tile's ``transform`` with its ancestors', so each tile's is its frame relative to its
parent's. Bounding volumes are ``region``s (radians and metres on WGS 84), which no
transform moves. Parents are refined by replacement: their children hold every
building of their area at full detail.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from vcm_core.atomic import write_bytes_atomic
from vcm_tiles import kernel
from vcm_tiles.ecef import column_major, enu_to_ecef
from vcm_tiles.plan import Plan

VERSION = "1.1"


def tileset(plan: Plan, summaries: dict[str, dict]) -> dict:
    """The tileset document from the plan and every tile's summary."""
    root = _tile(plan, plan.root, summaries, np.eye(4))
    error = max(root["geometricError"] * 2.0, kernel.SINGLE_TILE_ERROR_M)
    total = sum(s["buildings"] for s in summaries.values() if s["leaf"])
    return {"asset": {"version": VERSION, "generator": "vcm-tiles",
                      "tilesetVersion": plan.recipe_digest[:16]},
            "properties": {"buildings": {"minimum": 0, "maximum": total}},
            "geometricError": error, "root": root,
            "extras": {"buildings": total, "tiles": len(summaries)}}


def _tile(plan: Plan, key: str, summaries: dict[str, dict], parent_world: np.ndarray) -> dict:
    tile = plan.tiles[key]
    s = summaries[key]
    lon, lat, h = s["centre"]
    world = enu_to_ecef(lon, lat, h)
    out: dict = {"boundingVolume": {"region": s["region"]}, "geometricError": float(s["geometric_error_m"]),
                 "refine": "REPLACE", "transform": column_major(np.linalg.solve(parent_world, world))}
    if s["content"]:
        out["content"] = {"uri": s["content"]}
    if tile.children:
        out["children"] = [_tile(plan, k, summaries, world) for k in tile.children
                           if summaries[k]["region"] is not None]
        if not out["children"]:
            del out["children"]
    return out


def write(plan: Plan, summaries: dict[str, dict], out: Path) -> Path:
    doc = tileset(plan, summaries)
    path = out / "tileset.json"
    write_bytes_atomic(path, json.dumps(doc, indent=1).encode())
    return path
