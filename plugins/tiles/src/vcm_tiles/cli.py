"""``vcm tiles run`` (a recipe built tile by tile into a 3D Tiles folder) and
``vcm tiles serve`` (that folder in CesiumJS)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from vcm_core.cli_command import Command, number_in

#: A screenshot's sides, in pixels.
MIN_SIDE_PX, MAX_SIDE_PX = 16, 8192


def _configure(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    r = sub.add_parser("run", help="build a recipe's area tile by tile on Dask, as a 3D Tiles 1.1 tileset")
    r.add_argument("recipe", type=Path)
    r.add_argument("--out", type=Path, required=True, help="the tileset's folder (shared with every worker)")
    r.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                   help="override a recipe value, e.g. tiling.max_buildings=500")
    r.add_argument("--workers", type=number_in(int, 0), default=0,
                   help="local worker processes (default, or 0: one per core)")
    r.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="run on an existing Dask cluster instead of a local one")
    r.add_argument("--restart", action="store_true",
                   help="build afresh where the folder holds tiles of another version of the recipe")
    r.add_argument("--report-json", type=Path, default=None, help="also write the run report as JSON")
    s = sub.add_parser("serve", help="show a tileset in CesiumJS in the browser")
    s.add_argument("out", type=Path, help="the folder vcm tiles run wrote")
    s.add_argument("--host", default="127.0.0.1")
    s.add_argument("--port", type=number_in(int, 0, 65535), default=8765, help="(default 8765; 0: any free port)")
    s.add_argument("--screenshot", type=Path, default=None, metavar="PNG",
                   help="instead of serving, take the page's picture in headless Chromium and write it")
    s.add_argument("--size", default="1200x750", help="the picture's width x height in pixels")


def _check_destinations(args: argparse.Namespace) -> None:
    """The files the command writes (the report, the screenshot) can be written: before any work."""
    from vcm_core.atomic import destination_problem
    from vcm_core.errors import VcmError

    for flag, path, suffix in (("--report-json", getattr(args, "report_json", None), ".json"),
                               ("--screenshot", getattr(args, "screenshot", None), ".png")):
        problem = destination_problem(path, suffix) if path is not None else None
        if problem is not None:
            raise VcmError(f"{flag}: {problem}")


def _run(args: argparse.Namespace) -> int:
    _check_destinations(args)
    if args.action == "serve" and args.screenshot is not None:
        from vcm_core.atomic import write_bytes_atomic
        from vcm_core.errors import VcmError
        from vcm_tiles.serve import snapshot

        width, _, height = args.size.partition("x")
        if not (width.isdigit() and height.isdigit() and all(MIN_SIDE_PX <= int(v) <= MAX_SIDE_PX
                                                               for v in (width, height))):
            raise VcmError(f"--size {args.size!r}: give WIDTHxHEIGHT, each {MIN_SIDE_PX} to {MAX_SIDE_PX} pixels, "
                           "e.g. 1200x750")
        shot = snapshot(args.out, width=int(width), height=int(height))
        if shot.errors:
            raise VcmError("the page failed: " + "; ".join(shot.errors[:3]))
        write_bytes_atomic(args.screenshot, shot.png)
        print(f"wrote {args.screenshot} ({len(shot.shown)} tiles shown)", file=sys.stderr)
        return 0
    if args.action == "serve":
        from vcm_tiles.serve import TileServer

        server = TileServer(args.out, args.host, args.port).start()
        print(f"serving {args.out} at {server.url}/ (Ctrl-C stops)", file=sys.stderr)
        try:
            while True:
                time.sleep(3600)
        except KeyboardInterrupt:
            server.stop()
        return 0
    from vcm_tiles.region import run_region

    report = run_region(args.recipe, args.out, overrides=args.overrides, workers=args.workers,
                        scheduler=args.scheduler, restart=args.restart, stream=sys.stderr)
    print(report.format())
    if args.report_json:
        from vcm_core.atomic import write_bytes_atomic

        write_bytes_atomic(args.report_json, (json.dumps(report.as_dict(), indent=2) + "\n").encode())
    return 0


COMMAND = Command("tiles", "build a region tile by tile on Dask into 3D Tiles, and serve it to CesiumJS",
                  _configure, _run)
