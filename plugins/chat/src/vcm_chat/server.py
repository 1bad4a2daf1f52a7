"""The chat server: aiohttp serving the web client, the world's GLB, the members' heads
and the WebSocket protocol (``docs/chat-protocol.md``).

One process keeps its rooms in memory and its history in SQLite. Several processes
share rooms through Redis (:mod:`vcm_chat.bus`): members, sequence numbers and every
frame go through it, and each process delivers to its own connections. Where Redis
goes away, each process carries on with the members connected to it, and says so.
"""

from __future__ import annotations

import asyncio
import logging
import math
import secrets
import sqlite3
import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import orjson
from aiohttp import WSMsgType, web

from vcm_chat import protocol
from vcm_chat.bus import Bus, LocalBus, RedisBus
from vcm_chat.heads import HeadShop
from vcm_chat.protocol import ProtocolError, RateLimit, error_frame
from vcm_chat.rooms import Room
from vcm_chat.speech import Voices, rig_table
from vcm_chat.store import History

log = logging.getLogger("vcm.chat")

WEB = Path(str(resources.files("vcm_chat") / "web"))
#: The files the page needs from three.js (copied from npm's ``three`` by ``python -m vcm_chat.vendor``).
VENDOR_FILES = ("three.module.js", "three.core.js", "addons/loaders/GLTFLoader.js",
                "addons/utils/BufferGeometryUtils.js", "addons/controls/OrbitControls.js",
                "addons/utils/SkeletonUtils.js")


@dataclass
class Member:
    """Someone in a room: on this process (``ws`` set) or on another one."""

    name: str
    room: str
    seat: int
    look: dict[str, Any]
    head: str
    eye_m: float
    token: str = ""
    process: str = ""
    ws: web.WebSocketResponse | None = None
    rate: RateLimit = field(default_factory=RateLimit)

    def public(self) -> dict[str, Any]:
        return {"name": self.name, "seat": self.seat, "look": self.look,
                "head": {"url": f"/heads/{self.head}", "eye_m": round(self.eye_m, 4)}}

    def record(self) -> dict[str, Any]:
        """What other processes keep of this member."""
        return {**self.public(), "process": self.process}

    @classmethod
    def remote(cls, room: str, info: dict[str, Any], process: str) -> Member:
        """A member connected to another process, from its public fields."""
        head = info["head"]
        return cls(info["name"], room, info["seat"], info["look"], head["url"].rsplit("/", 1)[-1], head["eye_m"],
                   process=process)


class ChatServer:
    """Rooms, their members and their history, behind an aiohttp application."""

    def __init__(self, rooms: list[Room], *, world: Path | None, history: History, heads: HeadShop,
                 voices: Voices | None = None, redis_url: str | None = None,
                 allowed_origins: tuple[str, ...] = ()) -> None:
        self.rooms = {r.name: r for r in rooms}
        self.world = world
        self.history = history
        self.heads = heads
        self.voices = voices or Voices()
        self.allowed_origins = set(allowed_origins)
        self.process = secrets.token_hex(6)
        self.members: dict[str, dict[str, Member]] = {name: {} for name in self.rooms}
        self.bus: Bus = RedisBus(redis_url, self) if redis_url else LocalBus(self)
        self.rig = rig_table()
        self._check_vendor()

    @staticmethod
    def _check_vendor() -> None:
        missing = [f for f in VENDOR_FILES if not (WEB / "vendor" / f).exists()]
        if missing:
            raise FileNotFoundError(f"the web client's three.js files are missing ({', '.join(missing)}): run "
                                    "'python -m vcm_chat.vendor' (scripts/setup.sh does) after 'npm install'")

    # -- the application ------------------------------------------------------------

    def app(self) -> web.Application:
        app = web.Application(client_max_size=64 * 1024)
        app.router.add_get("/", self._index)
        app.router.add_get("/ws", self._socket)
        app.router.add_get("/world.glb", self._world)
        app.router.add_get("/heads/{name}", self._head)
        app.router.add_get("/rooms", self._rooms)
        app.router.add_static("/static/", WEB, follow_symlinks=False)
        app.on_startup.append(self._start)
        app.on_cleanup.append(self._stop)
        return app

    async def _start(self, app: web.Application) -> None:
        await self.bus.start()

    async def _stop(self, app: web.Application) -> None:
        for members in self.members.values():
            for m in list(members.values()):
                if m.ws is not None:
                    await m.ws.close(code=1001, message=b"server shutting down")
        await self.bus.stop()
        self.history.close()

    async def _index(self, request: web.Request) -> web.StreamResponse:
        return web.FileResponse(WEB / "index.html", headers={"Cache-Control": "no-cache"})

    async def _world(self, request: web.Request) -> web.StreamResponse:
        if self.world is None or not self.world.exists():
            raise web.HTTPNotFound(text="this server has no world")
        return web.FileResponse(self.world, headers={"Content-Type": "model/gltf-binary"})

    async def _head(self, request: web.Request) -> web.StreamResponse:
        path = self.heads.path(request.match_info["name"])
        if path is None:
            raise web.HTTPNotFound(text="no such head")
        return web.FileResponse(path, headers={"Content-Type": "model/gltf-binary"})

    async def _rooms(self, request: web.Request) -> web.StreamResponse:
        return web.json_response({"version": protocol.VERSION, "rooms": [
            {"name": r.name, "layout": r.layout, "hearing": r.hearing, "seats": len(r.seats),
             "members": len(self.members[r.name])} for r in self.rooms.values()]})

    # -- the socket -----------------------------------------------------------------

    def _origin_allowed(self, request: web.Request) -> bool:
        origin = request.headers.get("Origin")
        if origin is None:  # not a browser (bots, the Python client): nothing to forge
            return True
        return origin in self.allowed_origins or origin in (f"http://{request.host}", f"https://{request.host}")

    async def _socket(self, request: web.Request) -> web.StreamResponse:
        if not self._origin_allowed(request):
            raise web.HTTPForbidden(text=f"origin {request.headers.get('Origin')} may not open this chat")
        ws = web.WebSocketResponse(heartbeat=20.0, max_msg_size=protocol.MAX_FRAME_BYTES * 2)
        await ws.prepare(request)
        member: Member | None = None
        try:
            async for msg in ws:
                if msg.type not in (WSMsgType.TEXT, WSMsgType.BINARY):
                    continue
                try:
                    frame = protocol.parse(msg.data)
                    if member is None:
                        if frame["type"] != "join":
                            raise ProtocolError("not_joined", "join a room first")
                        member = await self._join(ws, protocol.parse_join(frame))
                    else:
                        await self._handle(member, frame)
                except ProtocolError as exc:
                    await self._send(ws, error_frame(exc.code, str(exc), id=_frame_id(msg.data)))
        finally:
            if member is not None and self.members[member.room].get(member.name) is member:
                await self._leave(member)
        return ws

    async def _join(self, ws: web.WebSocketResponse, join: protocol.Join) -> Member:
        room = self.rooms.get(join.room)
        if room is None:
            raise ProtocolError("unknown_room", f"no room {join.room!r}; rooms: {', '.join(self.rooms)}")
        members = self.members[room.name]
        old = members.get(join.name)
        if old is not None:
            if old.ws is None or not join.token or join.token != old.token:
                raise ProtocolError("name_taken", f"{join.name!r} is in {room.name} already; choose another name")
            await self._leave(old, replaced=True)  # the same member, reconnecting before its old socket closed
        seat = self._seat_for(room, join.seat)
        head, eye_m = await asyncio.to_thread(self.heads.head, join.look)
        member = Member(join.name, room.name, seat, join.look, head, eye_m, secrets.token_urlsafe(12), self.process, ws)
        if not await self.bus.claim(member):
            raise ProtocolError("name_taken", f"{join.name!r} is in {room.name} already; choose another name")
        members[member.name] = member
        # A reconnection gets everything after what it had; a first join the latest few.
        if join.since is not None:
            history = self.history.since(room.name, join.since, member.name)
        else:
            history = self.history.since(room.name, 0, member.name, protocol.HISTORY)
        await self._send(ws, {
            "type": "welcome", "v": protocol.VERSION,
            "room": {"name": room.name, "layout": room.layout, "hearing": room.hearing, "radius_m": room.radius_m,
                     "centre": list(room.centre),
                     "seats": [{"position": list(s.position), "facing_deg": s.facing_deg} for s in room.seats]},
            "you": {**member.public(), "token": member.token},
            "members": [m.public() for m in members.values() if m is not member],
            "history": history, "seq": await self.bus.last_seq(room.name), "world": "/world.glb",
            "rig": self.rig, "limits": {"text": protocol.MAX_TEXT, "burst": protocol.RATE_BURST,
                                        "per_s": protocol.RATE_PER_S}})
        await self.bus.publish(room.name, {"type": "presence", "event": "join", **member.public()}, None,
                               exclude=member.name)
        return member

    def _seat_for(self, room: Room, wanted: int | None) -> int:
        taken = {m.seat for m in self.members[room.name].values()}
        if wanted is not None:
            if not 0 <= wanted < len(room.seats):
                raise ProtocolError("bad_seat", f"{room.name} has seats 0 to {len(room.seats) - 1}")
            if wanted in taken:
                raise ProtocolError("seat_taken", f"seat {wanted} is taken")
            return wanted
        free = [k for k in range(len(room.seats)) if k not in taken]
        if not free:
            raise ProtocolError("room_full", f"{room.name} is full ({len(room.seats)} seats)")
        return free[0]

    async def _leave(self, member: Member, replaced: bool = False) -> None:
        members = self.members[member.room]
        if members.get(member.name) is member:
            del members[member.name]
        if replaced and member.ws is not None:
            await member.ws.close(code=4000, message=b"replaced by a new connection")
            return
        await self.bus.release(member)
        await self.bus.publish(member.room, {"type": "presence", "event": "leave", "name": member.name}, None)

    async def _handle(self, member: Member, frame: dict[str, Any]) -> None:
        kind = frame["type"]
        if kind == "ping":
            await self._send(member.ws, {"type": "pong", "time": time.time()})
        elif kind == "typing":
            await self.bus.publish(member.room, {"type": "typing", "name": member.name, "on": frame["on"]},
                                   self._audience(member, None), exclude=member.name)
        elif kind == "move":
            room = self.rooms[member.room]
            if frame["seat"] != member.seat:
                member.seat = self._seat_for(room, frame["seat"])
                await self.bus.update(member)
                await self.bus.publish(member.room, {"type": "presence", "event": "move", **member.public()}, None)
        elif kind == "say":
            await self._say(member, frame)

    async def _say(self, member: Member, frame: dict[str, Any]) -> None:
        if not member.rate.allow(time.monotonic()):
            raise ProtocolError("rate_limited", f"slow down: {protocol.RATE_PER_S:g} messages a second at most "
                                f"(a burst of {protocol.RATE_BURST}); try again in {member.rate.wait_s():.1f} s")
        to = frame.get("to")
        if to is not None and to not in self.members[member.room]:
            raise ProtocolError("unknown_member", f"nobody called {to!r} is in {member.room}")
        text = frame["text"]
        analysis, keys = self.voices.speak(f"{member.room}/{member.name}", text, member.look.get("seed"))
        audience = self._audience(member, to)
        for _attempt in range(8):
            seq = await self.bus.next_seq(member.room)
            message = {"type": "message", "seq": seq, "room": member.room, "from": member.name, "to": to,
                       "text": text, "time": round(time.time(), 3), "id": frame.get("id"), "analysis": analysis,
                       "keyframes": keys}
            try:
                self.history.add(member.room, seq, message, audience)
                break
            except sqlite3.IntegrityError:
                continue  # another process took this number while Redis was out of reach: take the next
        else:
            raise ProtocolError("busy", "the message could not be numbered; send it again")
        await self.bus.publish(member.room, message, audience)

    def _audience(self, member: Member, to: str | None) -> list[str] | None:
        """Who hears ``member``: one person (and the sender), those near, or the whole room (None)."""
        if to is not None:
            return sorted({member.name, to})
        room = self.rooms[member.room]
        if room.hearing != "near":
            return None
        here = room.seats[member.seat].position
        return sorted(m.name for m in self.members[member.room].values()
                      if math.dist(room.seats[m.seat].position[:2], here[:2]) <= room.radius_m)

    # -- delivery -------------------------------------------------------------------

    async def deliver(self, room: str, frame: dict[str, Any], audience: list[str] | None,
                      exclude: str | None = None) -> None:
        """Send ``frame`` to this process's members of ``room`` that hear it (the bus calls this)."""
        self._note(room, frame)
        data = orjson.dumps(frame).decode()
        wanted = None if audience is None else set(audience)
        for m in list(self.members.get(room, {}).values()):
            if m.ws is None or m.name == exclude or (wanted is not None and m.name not in wanted):
                continue
            try:
                await m.ws.send_str(data)
            except (ConnectionError, RuntimeError):
                pass  # closing: its own handler removes it

    def _note(self, room: str, frame: dict[str, Any]) -> None:
        """Keep the members of other processes as their presence frames say."""
        if frame.get("type") != "presence" or room not in self.members:
            return
        members = self.members[room]
        name = frame["name"]
        local = members.get(name)
        if local is not None and local.ws is not None:
            return
        if frame["event"] == "leave":
            members.pop(name, None)
        else:
            members[name] = Member.remote(room, frame, "remote")

    async def notify(self, text: str) -> None:
        """Tell every connection here something about the server (Redis lost, for one)."""
        log.warning("%s", text)
        for members in self.members.values():
            for m in list(members.values()):
                if m.ws is not None:
                    await self._send(m.ws, {"type": "notice", "message": text})

    @staticmethod
    async def _send(ws: web.WebSocketResponse | None, frame: dict[str, Any]) -> None:
        if ws is not None and not ws.closed:
            await ws.send_str(orjson.dumps(frame).decode())


def _frame_id(raw: str | bytes) -> Any:
    """The ``id`` of a frame, where it has one, to pair an error with what caused it."""
    try:
        frame = orjson.loads(raw)
    except orjson.JSONDecodeError:
        return None
    return frame.get("id") if isinstance(frame, dict) and isinstance(frame.get("id"), str | int) else None
