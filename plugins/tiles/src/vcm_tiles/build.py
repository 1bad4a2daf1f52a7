"""The two tasks of a tiled run, as Dask runs them: build a leaf, build a parent.

Each writes its files into the output folder itself (content GLB, the buildings it
passes up, the recipe's own outputs for a leaf) and its summary last, atomically:
the summary is the tile's "done" mark, so an interrupted run started again builds
only the tiles that have none, and a task retried after its worker died simply
writes the same files again.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import resource
import time
from pathlib import Path

from vcm_core.atomic import write_bytes_atomic
from vcm_core.errors import VcmError
from vcm_core.recipe import load_recipe
from vcm_core.recipe.model import LocationQuery
from vcm_core.registry import Registry
from vcm_core.run import run_recipe
from vcm_tiles import content as tc
from vcm_tiles import kernel
from vcm_tiles.plan import Plan, Tile

CONTENT = "content"
PLAN = "plan"
LOGS = "logs"
OUTPUTS = "tiles"


@dataclasses.dataclass(frozen=True)
class Job:
    """What a task needs to find its recipe and its tile (plain data: Dask sends it)."""

    recipe: str
    overrides: tuple[str, ...]
    out: str
    key: str
    #: The plan's recipe digest: a worker that outlives a run (on a shared cluster)
    #: reloads the plan when it changes.
    digest: str


@functools.lru_cache(maxsize=1)
def _registry() -> Registry:
    return Registry()


@functools.lru_cache(maxsize=4)
def _plan(out: str, digest: str) -> Plan:
    plan = Plan.load(Path(out) / PLAN)
    if plan is None or plan.recipe_digest != digest:
        raise VcmError(f"{out}: its tile plan is gone or was replaced while the run went on")
    return plan


def parent_budget(plan: Plan) -> int:
    """How many buildings a parent holds, and each child offers it."""
    return max(plan.max_buildings // kernel.PARENT_SHARE, 1)


def summary_path(out: Path, tile: Tile) -> Path:
    return out / CONTENT / f"{tile.file_stem}.json"


def peak_rss_mb() -> float:
    """This process's peak resident memory so far: Linux's high-water mark of its own
    address space (``VmHWM``). ``ru_maxrss`` would do elsewhere, but on Linux a process
    started by fork and exec inherits its parent's peak in it (a worker would report the
    planner's)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def build_leaf(job: Job) -> dict:
    """Run the recipe on one leaf's window; write its content, its candidates and its summary."""
    started = time.perf_counter()
    out = Path(job.out)
    plan = _plan(job.out, job.digest)
    tile = plan.tiles[job.key]
    registry = _registry()
    recipe = load_recipe(job.recipe, registry, list(job.overrides), out_dir=out / OUTPUTS / tile.file_stem)
    lon, lat = tile.centre
    height = recipe.location.height if recipe.location is not None else 0.0
    place = dataclasses.replace(recipe.location or LocationQuery(), lat=lat, lon=lon, height=height,
                                radius_m=None, bbox=tile.bbox, postcode=None)
    recipe = dataclasses.replace(recipe, location=place)
    (out / LOGS).mkdir(exist_ok=True)
    with open(out / LOGS / f"{tile.file_stem}.log", "w", encoding="utf-8") as log:
        scene, report = run_recipe(recipe, registry, stream=log, tty=False, allow_empty=True,
                                   window=plan.window(job.key))
    glb = tc.leaf_glb(scene)
    stem = out / CONTENT / tile.file_stem
    if glb is not None:
        write_bytes_atomic(stem.with_suffix(".glb"), glb)
    tc.leaf_candidates(scene, parent_budget(plan)).save(stem.with_suffix(".candidates.npz"))
    summary = {
        "key": tile.key, "leaf": True, "buildings": len(tc.buildings_of(scene)),
        "triangles": scene.stats()["triangles"], "content": f"{CONTENT}/{tile.file_stem}.glb" if glb else None,
        "content_bytes": len(glb) if glb else 0, "region": tc.leaf_region(scene), "geometric_error_m": 0.0,
        "centre": [lon, lat, height], "materials": tc.materials_of(scene), "report": report.as_dict(),
        "seconds": time.perf_counter() - started, "worker_pid": os.getpid(), "worker_peak_rss_mb": peak_rss_mb(),
    }
    tc.write_json_atomic(summary_path(out, tile), summary)
    return summary


def build_parent(job: Job) -> dict:
    """Gather the children's candidates, keep the most prominent, write the coarse content."""
    started = time.perf_counter()
    out = Path(job.out)
    plan = _plan(job.out, job.digest)
    tile = plan.tiles[job.key]
    children = [plan.tiles[k] for k in tile.children]
    summaries = [json.loads(summary_path(out, c).read_text()) for c in children]
    merged = tc.merge([tc.Candidates.load(out / CONTENT / f"{c.file_stem}.candidates.npz") for c in children])
    chosen = tc.coarsened(merged.best(parent_budget(plan)))
    materials = {m["id"]: m for s in summaries for m in s["materials"]}
    lon, lat = tile.centre
    glb = tc.parent_glb(chosen, (lon, lat), [materials[k] for k in sorted(materials)], f"tile {tile.key}")
    stem = out / CONTENT / tile.file_stem
    if glb is not None:
        write_bytes_atomic(stem.with_suffix(".glb"), glb)
    chosen.save(stem.with_suffix(".candidates.npz"))
    reduction = float(chosen.error_m.max()) if len(chosen) else 0.0
    error = max([chosen.left_out_m, reduction] + [s["geometric_error_m"] for s in summaries])
    regions = [s["region"] for s in summaries if s["region"]]
    summary = {
        "key": tile.key, "leaf": False, "buildings": len(chosen), "triangles": int(len(chosen.faces)),
        "content": f"{CONTENT}/{tile.file_stem}.glb" if glb else None, "content_bytes": len(glb) if glb else 0,
        "region": tc.union(regions) if regions else None, "geometric_error_m": error,
        "left_out_m": chosen.left_out_m, "reduction_error_m": reduction, "centre": [lon, lat, 0.0],
        "materials": list(materials.values()), "seconds": time.perf_counter() - started,
        "worker_pid": os.getpid(), "worker_peak_rss_mb": peak_rss_mb(),
    }
    tc.write_json_atomic(summary_path(out, tile), summary)
    return summary
