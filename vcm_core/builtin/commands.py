"""The base commands: ``vcm plugins``, ``vcm validate``, ``vcm run``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from vcm_core.cli_command import Command


def _registry(args: argparse.Namespace | None = None):
    """The registry of every component, built on first use; a plugin it leaves out that
    ``vcm`` has not warned of yet is warned of here."""
    from vcm_core.registry import Registry

    registry = getattr(args, "_registry", None)
    if registry is None:
        registry = Registry()
        warned = getattr(args, "_warned", None)
        if warned is not None:
            for name, broken in registry.broken.items():
                if name not in warned:
                    print(f"vcm: warning: {broken}", file=sys.stderr)
                    warned.add(name)
        if args is not None:
            args._registry = registry
    return registry


def plugins_listing(registry) -> list[dict]:
    """Every plugin with its distribution, version, hooks and components; broken ones with their error."""
    dists = registry.hooks.distributions()
    hooks = registry.hooks.hook_names()
    out = []
    for plugin in sorted(set(hooks) | {c.plugin for c in registry.components.values()}):
        if plugin in registry.broken:
            continue
        dist, version = dists.get(plugin, (None, None))
        comps = [
            {"name": c.name, "kind": c.kind, "summary": c.cls.summary(),
             **({"format": c.cls.format} if c.kind == "exporter" else {}),
             "params": c.cls.params.describe()}
            for c in sorted(registry.components.values(), key=lambda c: c.name) if c.plugin == plugin
        ]
        cmds = sorted(name for name, (owner, _) in registry.commands.items() if owner == plugin)
        out.append({"name": plugin, "distribution": dist, "version": version,
                    "hooks": hooks.get(plugin, []), "components": comps, "commands": cmds})
    for name, broken in sorted(registry.broken.items()):
        out.append({"name": name, "distribution": broken.distribution, "version": broken.version,
                    "broken": {"stage": broken.stage, "error": broken.error},
                    "hooks": [], "components": [], "commands": []})
    return sorted(out, key=lambda p: p["name"])


def _plugins_configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("name", nargs="?", default=None,
                   help="a plugin or component: show it in full, parameters included")
    p.add_argument("--json", action="store_true", help="print JSON")


def _plugins_run(args: argparse.Namespace) -> int:
    registry = _registry(args)
    listing = plugins_listing(registry)
    if args.name is not None:
        return _show_one(registry, listing, args.name, as_json=args.json)
    if args.json:
        print(json.dumps(listing, indent=2))
        return 0
    for plugin in listing:
        print(_heading(plugin))
        if "broken" in plugin:
            continue
        print(f"  hooks: {', '.join(plugin['hooks'])}")
        for comp in plugin["components"]:
            print(f"  {comp['kind']:<13} {comp['name']:<24} {comp['summary']}")
        if plugin["commands"]:
            print(f"  commands: {', '.join(plugin['commands'])}")
    return 0


def _heading(plugin: dict) -> str:
    """A plugin's first line in the listing (and its error on a second one, when it is broken)."""
    line = f"{plugin['name']}  {plugin['distribution'] or '(not installed)'} {plugin['version'] or ''}".rstrip()
    if "broken" in plugin:
        line += f"\n  BROKEN ({plugin['broken']['stage']}): {plugin['broken']['error']}"
    return line


def _show_one(registry, listing: list[dict], name: str, *, as_json: bool) -> int:
    """``vcm plugins NAME``: one component with its parameters, or one plugin with all of its."""
    from vcm_core.describe import describe_component
    from vcm_core.errors import VcmError

    if name in registry.components:
        info = registry.components[name]
        if as_json:
            entry = next(c for p in listing for c in p["components"] if c["name"] == name)
            print(json.dumps({**entry, "plugin": info.plugin}, indent=2))
        else:
            print(describe_component(info, registry))
        return 0
    plugin = next((p for p in listing if p["name"] == name), None)
    if plugin is None:
        import difflib

        names = sorted(registry.components) + [p["name"] for p in listing]
        close = difflib.get_close_matches(name, names, n=3, cutoff=0.5)
        hint = f"; did you mean: {', '.join(close)}?" if close else f"; known: {', '.join(names)}"
        raise VcmError(f"no plugin or component named {name!r}{hint}")
    if as_json:
        print(json.dumps(plugin, indent=2))
        return 0
    print(_heading(plugin))
    if "broken" in plugin:
        return 1
    if plugin["commands"]:
        print(f"  commands: {', '.join(plugin['commands'])}")
    for comp in plugin["components"]:
        print()
        print(describe_component(registry.components[comp["name"]], registry))
    return 0


def _describe_configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("component", help="a component name, e.g. gis.buildings")
    p.add_argument("--json", action="store_true", help="print JSON")


def _describe_run(args: argparse.Namespace) -> int:
    registry = _registry(args)
    return _show_one(registry, plugins_listing(registry), args.component, as_json=args.json)


def _validate_configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("recipe", type=Path)
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                   help="override a recipe value, e.g. steps[0].with.source=other.pbf")


def _validate_run(args: argparse.Namespace) -> int:
    from vcm_core.recipe import load_recipe

    recipe = load_recipe(args.recipe, _registry(args), args.overrides)
    print(f"{args.recipe}: ok ({len(recipe.steps)} steps, {len(recipe.outputs)} outputs)")
    return 0


def _run_configure(p: argparse.ArgumentParser) -> None:
    _validate_configure(p)
    p.add_argument("-o", "--out-dir", type=Path, default=None,
                   help="write outputs under DIR instead of beside the recipe")
    p.add_argument("--report-json", type=Path, default=None, help="also write the run report as JSON")
    p.add_argument("--allow-empty", action="store_true",
                   help="write the outputs even when the steps added nothing to draw")
    p.add_argument("--tiles", type=Path, default=None, metavar="DIR",
                   help="build the area tile by tile into DIR, a 3D Tiles tileset (the vcm-tiles plugin's "
                        "`vcm tiles run RECIPE --out DIR`, with its defaults)")


def _run_run(args: argparse.Namespace) -> int:
    from vcm_core.atomic import destination_problem, write_bytes_atomic
    from vcm_core.errors import VcmError
    from vcm_core.recipe import load_recipe
    from vcm_core.run import gc_paused, run_recipe

    registry = _registry(args)
    if args.tiles is not None:
        return _run_tiled(args, registry)
    recipe = load_recipe(args.recipe, registry, args.overrides, out_dir=args.out_dir)
    if recipe.tiling is not None:
        print(f"vcm: note: {args.recipe} has a tiling section; `vcm run` builds it whole, "
              "`vcm run --tiles DIR` tile by tile", file=sys.stderr)
    if args.report_json is not None:
        problem = destination_problem(args.report_json, suffix=".json")
        if problem is not None:
            raise VcmError(f"--report-json: {problem}")
    with gc_paused():  # until the scene is gone (see gc_paused)
        scene, report = run_recipe(recipe, registry, stream=sys.stderr, allow_empty=args.allow_empty)
        del scene
    print(report.format())
    if args.report_json:
        write_bytes_atomic(args.report_json, json.dumps(report.as_dict(), indent=2).encode())
    return 0


def _run_tiled(args: argparse.Namespace, registry) -> int:
    """``vcm run --tiles DIR``: handed to the ``tiles`` command of the plugin that has one."""
    from vcm_core.errors import VcmError

    if "tiles" not in registry.commands:
        raise VcmError("--tiles needs the vcm-tiles plugin, which is not installed (pip install vcm-tiles)")
    if args.out_dir is not None or args.allow_empty:
        raise VcmError("--tiles writes everything under its own DIR; leave out -o and --allow-empty")
    entry = registry.commands["tiles"][1]
    parser = argparse.ArgumentParser(prog="vcm tiles")
    entry.configure(parser)
    argv = ["run", str(args.recipe), "--out", str(args.tiles)]
    for override in args.overrides:
        argv += ["--set", override]
    if args.report_json is not None:
        argv += ["--report-json", str(args.report_json)]
    return entry.run(parser.parse_args(argv))


COMMANDS = [
    Command("plugins", "list installed plugins, their versions and components", _plugins_configure,
            _plugins_run),
    Command("describe", "show one component: what it does, its parameters, types, units and defaults",
            _describe_configure, _describe_run),
    Command("validate", "check a recipe without running it", _validate_configure, _validate_run),
    Command("run", "run a recipe and write its outputs", _run_configure, _run_run),
]
