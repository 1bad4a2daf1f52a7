"""The tile plan: a quadtree over the region, split by the buildings' density.

The buildings of the recipe's ``gis.buildings`` steps are indexed first
(:func:`vcm_gis.index.index_source`: record numbers and boxes, no geometry). A tile
splits in four at its centre while it holds more than ``max_buildings``; every
building goes to exactly one child (the quadrant its owner point falls in, the
lower edges closed and the upper ones open), so the leaves partition the buildings
with no duplicate and no gap. Each leaf also reads the features whose boxes reach
within ``margin_m`` of it: its neighbours', which later steps may need to see and the
runner takes out before the outputs (:class:`vcm_core.context.TileWindow`). A large
OSM source is cut with osmium's bounding-box extraction (``osmium extract``): one
extract for each of the largest tiles holding at most ``OSM_BUILDINGS_PER_EXTRACT``
buildings, over the whole boxes of every feature its leaves read, so that each of
those features has all its nodes in it. A small one, or any where osmium-tool is not
installed (the report says so), is read whole by every leaf.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from vcm_core.atomic import write_bytes_atomic
from vcm_core.context import TileWindow
from vcm_core.errors import VcmError
from vcm_core.geo import GeoFrame
from vcm_core.recipe.load import TILING
from vcm_core.recipe.model import Recipe
from vcm_core.registry import Registry
from vcm_core.run import resolve_origin
from vcm_gis.index import SourceIndex, index_source
from vcm_gis.readers import source_kind
from vcm_tiles import kernel

#: The generator whose buildings the plan indexes and tiles.
SOURCE_STEP = "gis.buildings"
PLAN_FILE = "plan.json"


@dataclass(frozen=True)
class Tile:
    """One node of the quadtree: its key ``z/x/y``, its box in degrees, its buildings
    (owned by it if it is a leaf, by its descendants otherwise) and its children."""

    key: str
    z: int
    x: int
    y: int
    bbox: tuple[float, float, float, float]  # west, south, east, north
    buildings: int
    children: tuple[str, ...] = ()

    @property
    def is_leaf(self) -> bool:
        return not self.children

    @property
    def file_stem(self) -> str:
        return self.key.replace("/", "_")

    @property
    def centre(self) -> tuple[float, float]:
        west, south, east, north = self.bbox
        return (west + east) / 2.0, (south + north) / 2.0


@dataclass
class Plan:
    """The whole quadtree, and where each leaf's window is kept."""

    folder: Path
    recipe_digest: str
    sources: list[str]
    tiles: dict[str, Tile]
    root: str
    max_buildings: int
    #: Per source: the extract (a tile's file stem) each leaf reads in its place, if any.
    extract_of: list[dict[str, str]]
    #: What the report should say about the plan (an extraction it could not make).
    notes: list[str]

    def leaves(self) -> list[Tile]:
        return [t for t in self.tiles.values() if t.is_leaf]

    def parents_deepest_first(self) -> list[list[Tile]]:
        """The tiles with children, one list per level, the deepest level first."""
        by_level: dict[int, list[Tile]] = {}
        for t in self.tiles.values():
            if not t.is_leaf:
                by_level.setdefault(t.z, []).append(t)
        return [sorted(by_level[z], key=lambda t: t.key) for z in sorted(by_level, reverse=True)]

    def window(self, key: str) -> TileWindow:
        """The leaf's records to read and to own, per source."""
        with np.load(self.folder / f"{self.tiles[key].file_stem}.npz") as data:
            records = {src: data[f"read_{i}"] for i, src in enumerate(self.sources)}
            owned = {src: data[f"own_{i}"] for i, src in enumerate(self.sources)}
        extracts = {src: str(self.folder / f"{self.extract_of[i][key]}.src{i}.osm.pbf")
                    for i, src in enumerate(self.sources) if key in self.extract_of[i]}
        return TileWindow(key=key, records=records, owned=owned, extracts=extracts)

    def save(self) -> None:
        doc = {"recipe_digest": self.recipe_digest, "sources": self.sources, "root": self.root,
               "max_buildings": self.max_buildings, "extract_of": self.extract_of, "notes": self.notes,
               "tiles": [{**asdict(t), "bbox": list(t.bbox), "children": list(t.children)}
                         for t in sorted(self.tiles.values(), key=lambda t: (t.z, t.x, t.y))]}
        write_bytes_atomic(self.folder / PLAN_FILE, json.dumps(doc, indent=1).encode())

    @classmethod
    def load(cls, folder: Path) -> Plan | None:
        path = folder / PLAN_FILE
        if not path.exists():
            return None
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
            tiles = {t["key"]: Tile(t["key"], t["z"], t["x"], t["y"], tuple(t["bbox"]), t["buildings"],
                                    tuple(t["children"])) for t in doc["tiles"]}
            return cls(folder, doc["recipe_digest"], doc["sources"], tiles, doc["root"], doc["max_buildings"],
                       doc["extract_of"], doc["notes"])
        except (ValueError, KeyError, TypeError):  # edited, or written by another version
            raise VcmError(f"{path}: not a tile plan this vcm can read; give another folder, or --restart to "
                           "build it afresh") from None


def make_plan(recipe: Recipe, registry: Registry, folder: Path) -> Plan:
    """Index the recipe's building sources and split its area into tiles; the leaves'
    windows are written to ``folder``."""
    tiling = recipe.tiling or TILING.validate({})[0]  # no tiling section: its defaults
    max_buildings, max_depth, margin_m = tiling["max_buildings"], tiling["max_depth"], tiling["margin_m"]
    steps = [s for s in recipe.steps if s.use == SOURCE_STEP]
    if not steps:
        raise VcmError(f"{recipe.path}: a tiled run splits the area by its buildings, and the recipe has no "
                       f"{SOURCE_STEP} step")
    indexes: list[SourceIndex] = []
    for step in steps:
        o = step.options
        indexes.append(index_source(o["source"], layer=o.get("layer"), id_field=o.get("id_field"), crs=o.get("crs")))
    sources = [TileWindow.source_key(ix.path) for ix in indexes]
    if len(set(sources)) != len(sources):
        raise VcmError(f"{recipe.path}: two {SOURCE_STEP} steps read the same source; a tiled run needs each "
                       "source once")
    inside = [_in_area(recipe, registry, ix) for ix in indexes]
    points = np.concatenate([ix.points[keep] for ix, keep in zip(indexes, inside)])
    which = np.concatenate([np.full(int(keep.sum()), i) for i, keep in enumerate(inside)]).astype(np.int64)
    records = np.concatenate([ix.records[keep] for ix, keep in zip(indexes, inside)])
    if not len(points):
        raise VcmError(f"{recipe.path}: no building of {', '.join(Path(s).name for s in sources)} lies in the "
                       "recipe's area, so there is nothing to tile")
    root_box = _root_box(recipe, points)
    tiles, members = split(points, root_box, max_buildings, max_depth)
    folder.mkdir(parents=True, exist_ok=True)
    boxes = [BoxIndex(ix.boxes) for ix in indexes]
    osm = [source_kind(ix.path) == "osm" for ix in indexes]
    cuts: list[dict[str, np.ndarray]] = [{} for _ in indexes]
    for tile in tiles.values():
        if not tile.is_leaf:
            continue
        idx = members[tile.key]
        arrays = {}
        for i, (ix, box_index) in enumerate(zip(indexes, boxes)):
            own = np.sort(records[idx][which[idx] == i])
            grown = _grown(tile.bbox, margin_m)
            arrays[f"own_{i}"] = own
            arrays[f"read_{i}"] = read = np.union1d(own, ix.records[box_index.meeting(grown)])
            if osm[i]:  # the box holding every node of every feature the leaf reads
                b = np.vstack([ix.boxes[np.isin(ix.records, read)], [grown]])
                cuts[i][tile.key] = np.concatenate([b[:, :2].min(axis=0), b[:, 2:].max(axis=0)])
        np.savez(folder / f"{tile.file_stem}.npz", **arrays)
    notes: list[str] = []
    extract_of: list[dict[str, str]] = [{} for _ in indexes]
    for i, ix in enumerate(indexes):
        if osm[i]:
            extract_of[i] = osm_extracts(ix.path, tiles, cuts[i], folder, i, notes)
    plan = Plan(folder, recipe.digest, sources, tiles, "0/0/0", max_buildings, extract_of, notes)
    plan.save()
    return plan


def extract_groups(tiles: dict[str, Tile], root: str = "0/0/0") -> dict[str, str]:
    """Each leaf's extract tile: its largest ancestor (or itself) of at most
    ``OSM_BUILDINGS_PER_EXTRACT`` buildings."""
    groups: dict[str, str] = {}
    stack = [root]
    while stack:
        tile = tiles[stack.pop()]
        if tile.is_leaf or tile.buildings <= kernel.OSM_BUILDINGS_PER_EXTRACT:
            below = [tile.key]
            while below:
                t = tiles[below.pop()]
                if t.is_leaf:
                    groups[t.key] = tile.key
                below.extend(t.children)
        else:
            stack.extend(tile.children)
    return groups


def osm_extracts(source: Path, tiles: dict[str, Tile], cuts: dict[str, np.ndarray], folder: Path, i: int,
                 notes: list[str]) -> dict[str, str]:
    """Cut a large OSM ``source`` into ``<tile>.src<i>.osm.pbf`` extracts with ``osmium
    extract``; each leaf's extract by its key. None for a small file, or (with a note)
    where osmium-tool is not installed."""
    if Path(source).stat().st_size < kernel.OSM_WHOLE_FILE_BYTES:
        return {}
    osmium = shutil.which("osmium")
    if osmium is None:
        notes.append(f"{Path(source).name}: osmium-tool is not installed (Debian: apt install osmium-tool), "
                     "so every tile read the whole file")
        return {}
    groups = extract_groups(tiles)
    boxes: dict[str, np.ndarray] = {}
    for leaf, group in groups.items():
        cut = cuts[leaf]
        seen = boxes.get(group)
        boxes[group] = cut if seen is None else np.concatenate([np.minimum(seen[:2], cut[:2]),
                                                                np.maximum(seen[2:], cut[2:])])
    stems = sorted(boxes)
    for start in range(0, len(stems), kernel.OSM_EXTRACTS_PER_PASS):
        batch = stems[start:start + kernel.OSM_EXTRACTS_PER_PASS]
        config = {"directory": str(folder), "extracts": [
            {"output": f"{tiles[key].file_stem}.src{i}.osm.pbf", "output_format": "pbf",
             "bbox": [float(v) for v in boxes[key]]} for key in batch]}
        config_path = folder / f"extracts{i}.json"
        config_path.write_text(json.dumps(config))
        done = subprocess.run([osmium, "extract", "--config", str(config_path), "--strategy", "simple",
                               "--overwrite", str(source)], capture_output=True, text=True, check=False)
        if done.returncode != 0:
            raise VcmError(f"{source}: osmium extract failed: {done.stderr.strip()[-500:]}")
    return {leaf: tiles[group].file_stem for leaf, group in groups.items()}


class BoxIndex:
    """Which of many small boxes meet a given box: the boxes sorted by the longitude of
    their centres, searched in the strip the query box widens by the largest half
    extent; the few large boxes are tested every time."""

    def __init__(self, boxes: np.ndarray) -> None:
        self.boxes = boxes
        half = (boxes[:, 2:] - boxes[:, :2]) / 2.0
        large = (half > kernel.LARGE_HALF_EXTENT_DEG).any(axis=1)
        small = np.flatnonzero(~large)
        centre_lon = (boxes[small, 0] + boxes[small, 2]) / 2.0
        order = np.argsort(centre_lon, kind="stable")
        self.small, self.centre_lon = small[order], centre_lon[order]
        self.reach = float(half[small, 0].max()) if len(small) else 0.0
        self.large = np.flatnonzero(large)

    def meeting(self, box: tuple[float, float, float, float]) -> np.ndarray:
        """Indices (sorted) of the boxes that meet ``box`` (west, south, east, north)."""
        west, south, east, north = box
        lo = np.searchsorted(self.centre_lon, west - self.reach, side="left")
        hi = np.searchsorted(self.centre_lon, east + self.reach, side="right")
        candidates = np.concatenate([self.small[lo:hi], self.large])
        b = self.boxes[candidates]
        hit = (b[:, 0] <= east) & (b[:, 2] >= west) & (b[:, 1] <= north) & (b[:, 3] >= south)
        return np.sort(candidates[hit])


def split(points: np.ndarray, box: tuple[float, float, float, float], max_buildings: int,
          max_depth: int) -> tuple[dict[str, Tile], dict[str, np.ndarray]]:
    """The quadtree over ``points`` (lon, lat) in ``box``, and each leaf's point indices."""
    tiles: dict[str, Tile] = {}
    members: dict[str, np.ndarray] = {}
    stack = [(0, 0, 0, box, np.arange(len(points)))]
    while stack:
        z, x, y, (west, south, east, north), idx = stack.pop()
        key = f"{z}/{x}/{y}"
        if len(idx) <= max_buildings or z >= max_depth:
            tiles[key] = Tile(key, z, x, y, (west, south, east, north), len(idx))
            members[key] = idx
            continue
        mid_lon, mid_lat = (west + east) / 2.0, (south + north) / 2.0
        quadrant = (points[idx, 0] >= mid_lon).astype(np.int64) + 2 * (points[idx, 1] >= mid_lat)
        children = []
        for q in range(4):
            part = idx[quadrant == q]
            if not len(part):
                continue
            east_half, north_half = q & 1, q >> 1
            child_box = (mid_lon if east_half else west, mid_lat if north_half else south,
                         east if east_half else mid_lon, north if north_half else mid_lat)
            cx, cy = 2 * x + east_half, 2 * y + north_half
            children.append(f"{z + 1}/{cx}/{cy}")
            stack.append((z + 1, cx, cy, child_box, part))
        tiles[key] = Tile(key, z, x, y, (west, south, east, north), len(idx), tuple(sorted(children)))
    return tiles, members


def _in_area(recipe: Recipe, registry: Registry, ix: SourceIndex) -> np.ndarray:
    """Which features' owner points lie in the recipe's area (all where it names none)."""
    keep = np.ones(len(ix.points), dtype=bool)
    loc = recipe.location
    if loc is None:
        return keep
    lon, lat = ix.points[:, 0], ix.points[:, 1]
    if loc.bbox is not None:
        west, south, east, north = loc.bbox
        keep &= (lon >= west) & (lon <= east) & (lat >= south) & (lat <= north)
    if loc.radius_m is not None:
        origin = resolve_origin(recipe, registry)
        if origin is not None:
            e, n = GeoFrame(origin).lonlat_to_local(lon, lat)
            keep &= np.hypot(e, n) <= loc.radius_m
    return keep


def _root_box(recipe: Recipe, points: np.ndarray) -> tuple[float, float, float, float]:
    """The recipe's box where it gives one, else the buildings' extent (its upper edges
    nudged out, since a tile's upper edges are open)."""
    loc = recipe.location
    if loc is not None and loc.bbox is not None:
        west, south, east, north = loc.bbox
        return (float(west), float(south), math.nextafter(float(east), math.inf),
                math.nextafter(float(north), math.inf))
    lo, hi = points.min(axis=0), points.max(axis=0)
    pad = kernel.REGION_PAD_DEG
    return float(lo[0] - pad), float(lo[1] - pad), float(hi[0] + pad), float(hi[1] + pad)


def _grown(bbox: tuple[float, float, float, float], margin_m: float) -> tuple[float, float, float, float]:
    west, south, east, north = bbox
    dlat = margin_m / kernel.METRES_PER_DEGREE
    dlon = dlat / max(math.cos(math.radians((south + north) / 2.0)), 1e-6)
    return west - dlon, south - dlat, east + dlon, north + dlat
