"""Run a validated recipe: resolve the place, run the steps, write every output atomically."""

from __future__ import annotations

import contextlib
import gc
import json
import sys
import time
from copy import deepcopy
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from vcm_core.atomic import staged_outputs
from vcm_core.components import run_step
from vcm_core.context import StepContext, TileWindow
from vcm_core.errors import LocationError, StepError, VcmError
from vcm_core.framing import frame_camera
from vcm_core.geo import GeoFrame, GeoPoint
from vcm_core.recipe.model import Output, Recipe, Step
from vcm_core.registry import Registry
from vcm_core.scene import Scene, Sun


@dataclass
class RunReport:
    """What a run did: per step and output, its time, counts and warnings."""

    recipe: str
    entries: list[tuple[str, float, dict[str, int], list[str]]] = field(default_factory=list)
    stats: dict[str, int] = field(default_factory=dict)
    outputs: list[Path] = field(default_factory=list)
    total_s: float = 0.0
    #: What a step or output tells beside its counts (``ctx.facts``), by entry label:
    #: the sun's position, a time-lapse's frames.
    facts: dict[str, dict] = field(default_factory=dict)

    def format(self) -> str:
        lines = [f"run report for {self.recipe}"]
        for label, seconds, counts, warnings in self.entries:
            lines.append(f"  {label:<32} {seconds:8.2f} s")
            for key in sorted(counts):
                lines.append(f"      {key:<40} {counts[key]:>8}")
            for key, value in self.facts.get(label, {}).items():
                if isinstance(value, list):
                    lines.append(f"      {key}:")
                    lines.extend(f"        {item}" for item in value)
                else:
                    lines.append(f"      {key}: {value}")
            for warning in warnings:
                lines.append(f"      warning: {warning}")
        lines.append("  scene: " + ", ".join(f"{v} {k}" for k, v in self.stats.items()))
        for path in self.outputs:
            lines.append(f"  wrote {path}")
        lines.append(f"  total {self.total_s:.2f} s")
        return "\n".join(lines)

    def as_dict(self) -> dict:
        return {"recipe": self.recipe, "total_s": self.total_s, "stats": self.stats,
                "outputs": [str(p) for p in self.outputs],
                "entries": [{"label": label, "seconds": s, "counts": dict(c), "warnings": w,
                             "facts": self.facts.get(label, {})} for label, s, c, w in self.entries]}


def resolve_origin(recipe: Recipe, registry: Registry) -> GeoPoint | None:
    """The scene origin from ``scene.location``: a position, a geocoded postcode, or None."""
    loc = recipe.location
    if loc is None:
        return None
    if loc.has_position:
        return GeoPoint(lat=loc.lat, lon=loc.lon, height=loc.height)
    if loc.postcode is not None:
        point = registry.hooks.geocode(loc)
        if point is None:
            raise LocationError(f"{recipe.path}: no installed plugin can look up postcode "
                                f"{loc.postcode!r}; give a gazetteer or a source with addr:postcode tags")
        return GeoPoint(lat=point.lat, lon=point.lon, height=loc.height, label=point.label)
    return None


def plugin_versions(recipe: Recipe, registry: Registry) -> dict[str, str]:
    """``{distribution: version}`` of the plugins the recipe's steps and outputs use."""
    dists = registry.hooks.distributions()
    used = {registry.components[s.use].plugin for s in recipe.steps}
    used |= {registry.formats[o.format].plugin for o in recipe.outputs}
    out = {}
    for plugin in sorted(used):
        name, version = dists.get(plugin, (plugin, "unknown"))
        out[name] = version
    return dict(sorted(out.items()))


@contextlib.contextmanager
def gc_paused():
    """Pause the cyclic garbage collector while a run builds its scene.

    A city is hundreds of thousands of long-lived objects and no reference cycles
    to speak of; the collector would rescan them all again and again (a third of
    the export time, measured on 100,000 buildings). Reference counting still frees
    everything as usual. A caller that drops the scene straight after the run (the
    ``vcm run`` command) holds the pause until then: the first collection after it
    would otherwise walk every object the run made (1.5 s for 100,000 buildings).
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


class EmptySceneError(VcmError):
    """The steps left nothing to draw; the message gives each step's counts."""


def run_recipe(recipe: Recipe, registry: Registry, *, stream: TextIO | None = None,
               tty: bool | None = None, allow_empty: bool = False,
               window: TileWindow | None = None) -> tuple[Scene, RunReport]:
    """Run ``recipe``; outputs appear only if every step and every exporter succeeds.

    A scene with no geometry after the steps fails the run before any output is
    written (``allow_empty`` writes it, with a warning in the report). With a
    ``window`` (one tile of a tiled run) the steps read and keep that tile's features,
    and the nodes they borrowed from its neighbours are taken out before the outputs.
    """
    with gc_paused():
        return _run(recipe, registry, stream=stream, tty=tty, allow_empty=allow_empty, window=window)


def _explain_empty(report: RunReport) -> str:
    """Why a scene came out empty: every step's counts and warnings, as the report has them."""
    lines = ["the steps added nothing to draw (0 triangles), so no output was written:"]
    for label, _, counts, warnings in report.entries:
        shown = ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) or "no counts"
        lines.append(f"  {label}: {shown}")
        lines.extend(f"    warning: {w}" for w in warnings)
    lines.append("  (vcm run --allow-empty writes an empty scene all the same)")
    return "\n".join(lines)


def _run_step(step: Step, scene: Scene, ctx: StepContext, where: str, report: RunReport) -> None:
    """Run one step as the runner does: its label shown, a plugin's bug named by the
    step's place in the recipe (``where``), its time, counts and facts reported."""
    assert ctx.stream is not None
    ctx.stream.write(f"{ctx.label}\n")
    t0 = time.perf_counter()
    try:
        run_step(step.instantiate(), scene, ctx)
    except VcmError:
        raise
    except Exception as exc:  # a plugin bug: name the step, keep the cause
        raise StepError(f"{where} ({step.use}) failed: {type(exc).__name__}: {exc}") from exc
    _record(report, step.label, time.perf_counter() - t0, ctx)


def _record(report: RunReport, label: str, seconds: float, ctx: StepContext) -> None:
    report.entries.append((label, seconds, dict(ctx.counts), ctx.warnings))
    if ctx.facts:
        report.facts[label] = dict(ctx.facts)


def _branch(scene: Scene, out: Output, recipe: Recipe, report: RunReport, stream: TextIO,
            tty: bool | None) -> Scene:
    """A copy of the finished scene with ``out``'s own steps run on it (the scene's ground
    and products, read-only, are shared)."""
    copy = deepcopy(scene, {id(scene.ground): scene.ground, id(scene.products): scene.products})
    for n, step in enumerate(out.steps):
        ctx = StepContext(label=f"[outputs[{out.index}] {n + 1}/{len(out.steps)}] {step.use}",
                          base_dir=recipe.base_dir, location=recipe.location, stream=stream, tty=tty)
        _run_step(step, copy, ctx, f"outputs[{out.index}].steps[{step.index}]", report)
    return copy


def _run(recipe: Recipe, registry: Registry, *, stream: TextIO | None, tty: bool | None,
         allow_empty: bool, window: TileWindow | None) -> tuple[Scene, RunReport]:
    stream = stream if stream is not None else sys.stderr
    started = time.perf_counter()
    report = RunReport(str(recipe.path))
    scene = Scene(name=recipe.name)
    if recipe.sun:
        scene.sun = Sun(azimuth_deg=recipe.sun["azimuth_deg"], elevation_deg=recipe.sun["elevation_deg"])
    origin = resolve_origin(recipe, registry)
    if origin is not None:
        scene.frame = GeoFrame(origin)
    scene.extras["recipe_digest"] = recipe.digest
    scene.extras["plugins"] = plugin_versions(recipe, registry)

    total = len(recipe.steps)
    for n, step in enumerate(recipe.steps, start=1):
        later = frozenset().union(*(getattr(s.component, "rebuilds", frozenset()) for s in recipe.steps[n:]))
        ctx = StepContext(label=f"[{n}/{total}] {step.label}", base_dir=recipe.base_dir,
                          location=recipe.location, stream=stream, tty=tty, rebuilt_later=later, window=window)
        _run_step(step, scene, ctx, f"steps[{step.index}]", report)
    if window is not None and window.borrowed:
        borrowed = {id(node) for node in window.borrowed}
        scene.nodes = [node for node in scene.nodes if id(node) not in borrowed]
        report.entries.append(("tile", 0.0, {"borrowed_from_neighbours": len(borrowed)}, []))

    stats = scene.stats()
    report.stats = stats
    notes = []
    if not stats.get("triangles"):
        if not allow_empty:
            raise EmptySceneError(_explain_empty(report))
        notes.append("the scene is empty (0 triangles); written because of --allow-empty")
    if scene.frame is None:
        notes.append("the scene has no place on Earth: no scene.location, and no step set one from its "
                     "data, so the outputs carry no geo-reference; give scene.location {lat, lon}")
    if notes:
        report.entries.append(("scene", 0.0, {}, notes))
        for note in notes:
            stream.write(f"warning: {note}\n")
    if not scene.cameras:
        scene.cameras.append(frame_camera(scene))
    branches: dict[str, Scene] = {}  # outputs' own steps, by their recipe text: one copy each
    with staged_outputs() as stage:
        for out in recipe.outputs:
            target = scene
            if out.steps:
                key = json.dumps(recipe.data["outputs"][out.index].get("steps"), sort_keys=True)
                if key not in branches:
                    branches[key] = _branch(scene, out, recipe, report, stream, tty)
                target = branches[key]
            ctx = StepContext(label=f"output {out.format}", base_dir=recipe.base_dir,
                              location=recipe.location, stream=stream, tty=tty)
            t0 = time.perf_counter()
            tmp = stage(out.path)
            try:
                out.exporter.configured(out.options).write(target, tmp, ctx)
            except VcmError:
                raise
            except Exception as exc:
                raise StepError(f"outputs[{out.index}] ({out.format} -> {out.path}) failed: "
                                f"{type(exc).__name__}: {exc}") from exc
            _record(report, f"{out.format} -> {out.path.name}", time.perf_counter() - t0, ctx)
    report.outputs.extend(out.path for out in recipe.outputs)
    report.total_s = time.perf_counter() - started
    return scene, report
