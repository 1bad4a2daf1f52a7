"""Load and validate a recipe file: every problem is found before any step runs."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from vcm_core.atomic import destination_problem
from vcm_core.components import STEP_KINDS, Component
from vcm_core.params import Issue, Param, Schema
from vcm_core.recipe.errors import Mark, Problem, RecipeError
from vcm_core.recipe.model import LocationQuery, Output, Recipe, Step
from vcm_core.recipe.overrides import apply_overrides
from vcm_core.recipe.yamlpos import LocDict, load_yaml, mark_at, plain, read_text
from vcm_core.registry import Registry

#: The recipe schema version this code reads.
SCHEMA_VERSION = 1

LOCATION = Schema(
    lat=Param("float", None, "latitude of the scene origin", unit="deg", min=-90, max=90),
    lon=Param("float", None, "longitude of the scene origin", unit="deg", min=-180, max=180),
    height=Param("float", 0.0, "ellipsoidal height of the origin", unit="m", min=-500, max=9000),
    radius_m=Param("float", None, "keep only what lies within this distance of the origin",
                   unit="m", min=1, max=100_000),
    bbox=Param("list", None, "keep only what lies in [west, south, east, north]", unit="deg",
               item=Param("float", min=-180, max=180)),
    postcode=Param("str", None, "a postcode to centre the scene on (looked up offline)"),
    gazetteer=Param("path", None, "a postcode table to look the postcode up in "
                    "(OS Code-Point Open zip); default: the steps' own sources", must_exist=True),
)
SUN = Schema(
    azimuth_deg=Param("float", 210.0, "sun azimuth, clockwise from north", unit="deg", min=0, max=360),
    elevation_deg=Param("float", 40.0, "sun elevation above the horizon", unit="deg", min=1, max=90),
)
SCENE = Schema(
    name=Param("str", "scene", "the scene's name, written into outputs"),
    location=Param("mapping", None, "where on Earth the scene is", fields=LOCATION),
    sun=Param("mapping", None, "the sun's direction (later: from date, time and place)", fields=SUN),
)
STEP = Schema(**{
    "use": Param("str", help="the component to run, '<plugin>.<component>'"),
    "with": Param("mapping", {}, "the component's parameters"),
    "name": Param("str", None, "a label for progress and the run report"),
})
OUTPUT = Schema(**{
    "format": Param("str", help="an output format, e.g. glb, gltf, png"),
    "path": Param("str", help="the file to write, relative to the recipe (or to -o DIR)"),
    "with": Param("mapping", {}, "the exporter's parameters"),
    "steps": Param("list", [], "steps run on a copy of the finished scene for this output alone (a "
                   "style, say), so one recipe writes several versions of one city; outputs with the same "
                   "steps share one copy", item=Param("mapping")),
})
TILING = Schema(
    max_buildings=Param("int", 2000, "split a tile in four while it holds more buildings than this",
                        min=1, max=1_000_000),
    margin_m=Param("float", 30.0, "how far beyond its edges a tile reads its neighbours' features, for "
                   "steps that need to see them", unit="m", min=0, max=10_000),
    max_depth=Param("int", 16, "the deepest level of the quadtree", min=0, max=30),
)
TOP = Schema(
    vcm=Param("int", help=f"the recipe schema version (this vcm reads {SCHEMA_VERSION})"),
    scene=Param("mapping", {}, "the scene's name and place", fields=SCENE),
    steps=Param("list", help="the components that build the scene, in order", item=Param("mapping")),
    outputs=Param("list", [], "the files to write", item=Param("mapping")),
    tiling=Param("mapping", None, "build the area tile by tile (vcm tiles run): a quadtree split by "
                 "the buildings' density", fields=TILING),
)


class _Collector:
    def __init__(self, root: Any, file: str) -> None:
        self.root, self.file, self.problems = root, file, []

    def add(self, path: tuple[str | int, ...], message: str, hints: tuple[str, ...] = (),
            at_key: bool = False) -> None:
        mark = mark_at(self.root, path, at_key, Mark(self.file, 1, 1))
        self.problems.append(Problem(mark, path, message, tuple(hints)))

    def extend(self, issues: list[Issue]) -> None:
        for issue in issues:
            self.add(issue.path, issue.message, issue.hints, issue.at_key)


def load_recipe(path: str | Path, registry: Registry, overrides: list[str] | None = None,
                out_dir: str | Path | None = None) -> Recipe:
    """Read, override and validate ``path``; raise :class:`RecipeError` listing all problems."""
    path = Path(path)
    file = str(path)
    root = load_yaml(read_text(path), file)
    if not isinstance(root, LocDict):
        raise RecipeError([Problem(Mark(file, 1, 1), (), "a recipe must be a YAML mapping "
                                   "with the keys vcm, scene, steps, outputs")])
    apply_overrides(root, list(overrides or ()))
    base = path.resolve().parent
    out_base = Path(out_dir).resolve() if out_dir is not None else base
    found = _Collector(root, file)

    top, issues = TOP.validate(root, (), base)
    found.extend(issues)
    if top.get("vcm") is not None and top["vcm"] != SCHEMA_VERSION:
        found.add(("vcm",), f"unsupported recipe schema version {top['vcm']}; "
                  f"this vcm reads version {SCHEMA_VERSION}")

    scene = top.get("scene") or {}
    raw_scene = root.get("scene") if isinstance(root.get("scene"), dict) else {}
    raw_location = raw_scene.get("location") if isinstance(raw_scene.get("location"), dict) else {}
    location = _location(scene.get("location"), raw_location, found)

    steps = _steps(top.get("steps") or [], ("steps",), registry, base, found)
    if not steps and not found.problems and isinstance(top.get("steps"), list):
        found.add(("steps",), "a recipe needs at least one step")

    outputs: list[Output] = []
    written: dict[Path, int] = {}
    for i, raw in enumerate(top.get("outputs") or []):
        if not isinstance(raw, dict):
            continue
        checked, issues = OUTPUT.validate(raw, ("outputs", i), base)
        found.extend(issues)
        fmt, rel = checked.get("format"), checked.get("path")
        if not isinstance(fmt, str) or not isinstance(rel, str):
            continue
        info = registry.formats.get(fmt)
        if info is None:
            hints = _format_hints(fmt, registry)
            found.add(("outputs", i, "format"), f"unknown output format {fmt!r}", hints)
            continue
        options, issues = info.cls.params.validate(checked.get("with") or {}, ("outputs", i, "with"), base)
        found.extend(issues)
        if not issues:
            found.extend(_own_checks(info.cls, options, ("outputs", i, "with")))
        if Path(rel).is_absolute() or ".." in Path(rel).parts:
            found.add(("outputs", i, "path"), "output paths must be relative and stay below the "
                      "output folder")
            continue
        destination = out_base / rel
        other = _format_of_suffix(destination, registry)
        if other is not None and other != fmt and destination.suffix.lower() not in info.cls.suffixes:
            usual = info.cls.suffixes[0] if info.cls.suffixes else ""
            found.add(("outputs", i, "path"), f"{rel} ends in {destination.suffix}, the suffix of {other} files, "
                      f"but this output writes {fmt}",
                      (f"name it {Path(rel).with_suffix(usual)}, or give format: {other}" if usual
                       else f"give format: {other}",))
            continue
        if destination in written:
            found.add(("outputs", i, "path"), f"{destination} is also outputs[{written[destination]}]; "
                      "give each output its own file")
            continue
        written[destination] = i
        problem = destination_problem(destination)
        if problem is not None:
            found.add(("outputs", i, "path"), f"cannot write this output: {problem}")
            continue
        branch = _steps(checked.get("steps") or [], ("outputs", i, "steps"), registry, base, found,
                        label=f"outputs[{i}] ")
        outputs.append(Output(i, fmt, destination, options, info.cls, branch))

    if found.problems:
        raise RecipeError(found.problems)

    data = plain(root)
    digest = hashlib.sha256(json.dumps(data, sort_keys=True, separators=(",", ":"),
                                       ensure_ascii=True).encode()).hexdigest()
    if location is not None:
        location.sources = tuple(_input_files(steps))
    return Recipe(path=path, base_dir=base, name=scene.get("name") or "scene", location=location,
                  steps=steps, outputs=outputs, digest=digest, sun=scene.get("sun"), data=data,
                  tiling=top.get("tiling"))


def _steps(raws: list[Any], at: tuple[str | int, ...], registry: Registry, base: Path, found: _Collector,
           label: str = "") -> list[Step]:
    """The steps listed at ``at`` (the recipe's, or an output's own), each resolved to its
    component and its options validated; problems go to ``found``."""
    steps: list[Step] = []
    for i, raw in enumerate(raws):
        if not isinstance(raw, dict):
            continue
        checked, issues = STEP.validate(raw, (*at, i), base)
        found.extend(issues)
        use = checked.get("use")
        if not isinstance(use, str):
            continue
        info = registry.components.get(use)
        if info is None or info.kind not in STEP_KINDS:
            what = f"{use!r} is a {info.kind}, not a recipe step" if info else f"unknown component {use!r}"
            found.add((*at, i, "use"), what, tuple(registry.suggest(use, STEP_KINDS)))
            continue
        options, issues = info.cls.params.validate(checked.get("with") or {}, (*at, i, "with"), base)
        found.extend(issues)
        if not issues:
            found.extend(_own_checks(info.cls, options, (*at, i, "with")))
        steps.append(Step(i, use, options, info.cls, label + (checked.get("name") or use)))
    return steps


def _own_checks(cls: type[Component], options: dict[str, Any], path: tuple[str | int, ...]) -> list[Issue]:
    """The component's :meth:`~vcm_core.components.Component.check`, placed under ``path``."""
    try:
        issues = cls.check(options)
    except Exception as exc:  # noqa: BLE001 - a plugin bug must name the plugin, not crash validation
        return [Issue(path, f"{cls.name}.check() failed: {type(exc).__name__}: {exc}")]
    return [Issue((*path, *issue.path), issue.message, issue.hints, issue.at_key) for issue in issues]


def _input_files(steps: list[Step]) -> list[Path]:
    """Every file the steps' own ``path`` parameters name (not those nested in a list or
    mapping, such as a joined table), in recipe order, once each."""
    out: dict[Path, None] = {}
    for step in steps:
        for name, param in step.component.params.params.items():
            value = step.options.get(name)
            if param.type == "path" and isinstance(value, Path):
                out[value] = None
    return list(out)


def _format_of_suffix(path: Path, registry: Registry) -> str | None:
    """The format whose usual file suffix ``path`` has (``.png``: png, the one named like
    it among those sharing it), or None."""
    suffix = path.suffix.lower()
    named = sorted(name for name, info in registry.formats.items() if info.cls.suffixes[:1] == (suffix,))
    return suffix[1:] if suffix[1:] in named else (named[0] if named else None)


def _format_hints(fmt: str, registry: Registry) -> tuple[str, ...]:
    import difflib

    close = difflib.get_close_matches(fmt, list(registry.formats), n=3, cutoff=0.5)
    if close:
        return (f"did you mean: {', '.join(close)}?",)
    return (f"known formats: {', '.join(sorted(registry.formats))}",)


def _location(raw: dict | None, written: dict, found: _Collector) -> LocationQuery | None:
    """``raw`` holds the converted values (None where invalid); ``written`` what the file says."""
    if not raw:
        return None
    where = ("scene", "location")
    has_lat, has_lon = written.get("lat") is not None, written.get("lon") is not None
    if has_lat != has_lon:
        found.add(where, "give both lat and lon, or neither")
    if written.get("postcode") is not None and (has_lat or has_lon):
        found.add((*where, "postcode"), "give either a postcode or lat/lon, not both")
    bbox = raw.get("bbox")
    if bbox is not None:
        if len(bbox) != 4 or None in bbox:
            found.add((*where, "bbox"), "bbox must be [west, south, east, north]")
            bbox = None
        elif not (bbox[0] < bbox[2] and bbox[1] < bbox[3]):
            found.add((*where, "bbox"), "bbox must have west < east and south < north")
            bbox = None
    if raw.get("gazetteer") is not None and raw.get("postcode") is None:
        found.add((*where, "gazetteer"), "a gazetteer is only used with a postcode")
    return LocationQuery(
        lat=raw.get("lat"), lon=raw.get("lon"), height=raw.get("height") or 0.0,
        radius_m=raw.get("radius_m"), bbox=tuple(bbox) if bbox else None,
        postcode=raw.get("postcode"), gazetteer=raw.get("gazetteer"),
    )
