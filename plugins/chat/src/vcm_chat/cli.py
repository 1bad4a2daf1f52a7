"""``vcm chat serve RECIPE``: build the recipe's world once, then serve the chat."""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import replace
from pathlib import Path

from vcm_core.cli_command import Command, number_in
from vcm_core.errors import InputError, VcmError


def _configure(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    s = sub.add_parser("serve", help="build a recipe's world and serve the chat in it")
    s.add_argument("recipe", type=Path, help="a city recipe; its chat.rooms step names the rooms (else one "
                   "room, lobby, at the scene origin)")
    s.add_argument("--host", default="127.0.0.1", help="the address to listen on (default 127.0.0.1)")
    s.add_argument("--port", type=number_in(int, 0, 65535), default=8000, help="the port (default 8000)")
    s.add_argument("--db", type=Path, default=None,
                   help="the SQLite file of the chat history (default: chat.sqlite in the work folder)")
    s.add_argument("--redis", default=None, metavar="URL",
                   help="share rooms with other processes through this Redis server (redis://host:port/0)")
    s.add_argument("--work", type=Path, default=None,
                   help="where the world's GLB and the heads are kept (default: a folder per recipe under "
                        "$XDG_CACHE_HOME/vcm/chat, ~/.cache by default)")
    s.add_argument("--rebuild", action="store_true", help="build the world again even if it is kept")
    s.add_argument("--allow-origin", action="append", default=[], metavar="ORIGIN",
                   help="a web origin besides the server's own whose pages may open the chat (repeatable)")


def _cache_root() -> Path:
    """``$XDG_CACHE_HOME/vcm/chat`` (``~/.cache`` by default), beside the face plugin's assets."""
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "vcm" / "chat"


def build_world(recipe_path: Path, work: Path | None, rebuild: bool, stream=sys.stderr):
    """Run the recipe (once per recipe digest) and keep its GLB and rooms; return
    (the work folder, the world GLB, the rooms)."""
    from vcm_chat.heads import write_glb
    from vcm_chat.rooms import Room, rooms_of
    from vcm_core.atomic import write_bytes_atomic
    from vcm_core.recipe import load_recipe
    from vcm_core.registry import Registry
    from vcm_core.run import run_recipe

    registry = Registry()
    recipe = load_recipe(recipe_path, registry)
    work = work or _cache_root() / recipe.digest[:16]
    world, rooms_file = work / "world.glb", work / "rooms.json"
    rooms = None if rebuild or not world.exists() else _kept_rooms(rooms_file)
    if rooms is None:
        work.mkdir(parents=True, exist_ok=True)
        stream.write(f"vcm chat: building the world of {recipe_path}\n")
        scene, _ = run_recipe(replace(recipe, outputs=[]), registry, stream=stream)
        write_glb(scene, world)
        kept = json.dumps([r.as_dict() for r in rooms_of(scene)], indent=1)
        # The rooms last: a world is kept only once both are written.
        write_bytes_atomic(rooms_file, kept.encode())
        rooms = [Room.from_dict(r) for r in json.loads(kept)]  # as a later start reads them
    return work, world, rooms


def _kept_rooms(path: Path) -> list | None:
    """The rooms kept beside a built world, or None where there are none or they cannot
    be read (a cache edited or cut short): the world is then built again."""
    from vcm_chat.rooms import Room

    try:
        return [Room.from_dict(r) for r in json.loads(path.read_text(encoding="utf-8"))]
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _check_address(host: str, port: int) -> None:
    """Fail where the server could not listen on ``host:port`` (a port taken, an address
    not this machine's), as binding it the way aiohttp will shows."""
    import socket

    try:
        family, kind, proto, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0]
    except socket.gaierror as exc:
        raise VcmError(f"--host {host}: {exc.strerror}") from None
    with socket.socket(family, kind, proto) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as aiohttp does
        try:
            probe.bind(address)
        except OSError as exc:
            raise VcmError(f"cannot listen on {host}:{port}: {exc.strerror}") from None


def _check_redis(url: str) -> None:
    """Fail where ``--redis`` is no Redis URL, or no Redis answers there."""
    import redis

    try:
        client = redis.Redis.from_url(url, socket_connect_timeout=5, socket_timeout=5)
    except ValueError as exc:  # not redis://, rediss:// or unix://
        raise VcmError(f"--redis {url}: {exc}") from None
    try:
        client.ping()
    except redis.RedisError as exc:
        raise VcmError(f"--redis {url}: no Redis answers there ({exc})") from None
    finally:
        client.close()


def _check_serving(args: argparse.Namespace) -> None:
    """What the server will need besides the world: its address, its work folder, and
    the Redis it shares rooms through."""
    from vcm_core.atomic import folder_problem

    _check_address(args.host, args.port)
    problem = folder_problem(args.work) if args.work is not None else None
    if problem is not None:
        raise VcmError(f"--work {args.work}: {problem}")
    if args.redis:
        _check_redis(args.redis)


def _run(args: argparse.Namespace) -> int:
    import logging

    from aiohttp import web

    from vcm_chat.heads import HeadShop
    from vcm_chat.server import ChatServer
    from vcm_chat.store import History

    if args.action != "serve":
        raise InputError(f"unknown action {args.action!r}")
    if not args.recipe.exists():
        raise InputError(f"{args.recipe}: no such recipe")
    _check_serving(args)  # before the world, which can take minutes to build
    logging.basicConfig(level=logging.INFO, format="vcm chat: %(message)s", stream=sys.stderr)
    logging.getLogger("aiohttp.access").setLevel(logging.WARNING)
    given = History(args.db) if args.db else None  # a --db that cannot serve fails before the build
    work, world, rooms = build_world(args.recipe, args.work, args.rebuild)
    history = given or History(work / "chat.sqlite")
    try:
        server = ChatServer(rooms, world=world, history=history, heads=HeadShop(work / "heads"),
                            redis_url=args.redis, allowed_origins=tuple(args.allow_origin))
    except FileNotFoundError as exc:
        raise InputError(str(exc)) from None
    names = ", ".join(f"{r.name} ({r.layout}, {len(r.seats)} seats)" for r in rooms)
    print(f"vcm chat: serving {args.recipe} at http://{args.host}:{args.port}/ ; rooms: {names}", file=sys.stderr,
          flush=True)
    web.run_app(server.app(), host=args.host, port=args.port, print=None, handle_signals=True)
    return 0


COMMAND = Command("chat", "the chat world: serve a recipe's city with rooms where faces speak", _configure, _run)
