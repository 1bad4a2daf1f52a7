"""The base commands: ``vcm plugins``, ``vcm validate``, ``vcm run``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from vcm_core.cli_command import Command


def _registry():
    from vcm_core.registry import Registry

    return Registry()


def plugins_listing(registry) -> list[dict]:
    """Every plugin with its distribution, version, hooks and components."""
    dists = registry.hooks.distributions()
    hooks = registry.hooks.hook_names()
    out = []
    for plugin in sorted(set(hooks) | {c.plugin for c in registry.components.values()}):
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
    return out


def _plugins_configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")


def _plugins_run(args: argparse.Namespace) -> int:
    listing = plugins_listing(_registry())
    if args.json:
        print(json.dumps(listing, indent=2))
        return 0
    for plugin in listing:
        print(f"{plugin['name']}  {plugin['distribution'] or '(not installed)'} {plugin['version'] or ''}".rstrip())
        print(f"  hooks: {', '.join(plugin['hooks'])}")
        for comp in plugin["components"]:
            print(f"  {comp['kind']:<13} {comp['name']:<24} {comp['summary']}")
        if plugin["commands"]:
            print(f"  commands: {', '.join(plugin['commands'])}")
    return 0


def _validate_configure(p: argparse.ArgumentParser) -> None:
    p.add_argument("recipe", type=Path)
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                   help="override a recipe value, e.g. steps[0].with.source=other.pbf")


def _validate_run(args: argparse.Namespace) -> int:
    from vcm_core.recipe import load_recipe

    recipe = load_recipe(args.recipe, _registry(), args.overrides)
    print(f"{args.recipe}: ok ({len(recipe.steps)} steps, {len(recipe.outputs)} outputs)")
    return 0


def _run_configure(p: argparse.ArgumentParser) -> None:
    _validate_configure(p)
    p.add_argument("-o", "--out-dir", type=Path, default=None,
                   help="write outputs under DIR instead of beside the recipe")
    p.add_argument("--report-json", type=Path, default=None, help="also write the run report as JSON")


def _run_run(args: argparse.Namespace) -> int:
    from vcm_core.atomic import write_bytes_atomic
    from vcm_core.recipe import load_recipe
    from vcm_core.run import gc_paused, run_recipe

    registry = _registry()
    recipe = load_recipe(args.recipe, registry, args.overrides, out_dir=args.out_dir)
    with gc_paused():  # until the scene is gone (see gc_paused)
        scene, report = run_recipe(recipe, registry, stream=sys.stderr)
        del scene
    print(report.format())
    if args.report_json:
        write_bytes_atomic(args.report_json, json.dumps(report.as_dict(), indent=2).encode())
    return 0


COMMANDS = [
    Command("plugins", "list installed plugins, their versions and components", _plugins_configure,
            _plugins_run),
    Command("validate", "check a recipe without running it", _validate_configure, _validate_run),
    Command("run", "run a recipe and write its outputs", _run_configure, _run_run),
]
