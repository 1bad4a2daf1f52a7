"""How a server process shares its rooms: with nobody (:class:`LocalBus`), or with other
processes through Redis (:class:`RedisBus`): pub/sub for frames, a hash of members per
room, a counter of sequence numbers per room, and a heartbeat key per process so that the
members of a process that died are not kept.
"""

from __future__ import annotations

import asyncio
import json
import logging
from collections.abc import Awaitable, Callable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from vcm_chat.server import ChatServer, Member

log = logging.getLogger("vcm.chat")

CHANNEL = "vcm:chat:frames"
HEARTBEAT_S = 3.0
HEARTBEAT_TTL_S = 10


class Bus:
    """What the server asks of whatever shares its rooms."""

    async def start(self) -> None: ...

    async def stop(self) -> None: ...

    async def claim(self, member: Member) -> bool:
        """Take ``member``'s name in its room; False where another process has it."""
        return True

    async def release(self, member: Member) -> None: ...

    async def update(self, member: Member) -> None: ...

    async def next_seq(self, room: str) -> int:
        raise NotImplementedError

    async def last_seq(self, room: str) -> int:
        raise NotImplementedError

    async def publish(self, room: str, frame: dict[str, Any], audience: list[str] | None,
                      exclude: str | None = None) -> None:
        raise NotImplementedError


class LocalBus(Bus):
    """One process: sequence numbers follow the history, frames go straight to delivery."""

    def __init__(self, server: ChatServer) -> None:
        self.server = server

    async def next_seq(self, room: str) -> int:
        return self.server.history.last_seq(room) + 1

    async def last_seq(self, room: str) -> int:
        return self.server.history.last_seq(room)

    async def publish(self, room: str, frame: dict[str, Any], audience: list[str] | None,
                      exclude: str | None = None) -> None:
        await self.server.deliver(room, frame, audience, exclude)


class RedisBus(Bus):
    """Several processes sharing rooms through the Redis server at ``url``.

    Where Redis cannot be reached, the process says so to its log and its connections
    and carries on as a :class:`LocalBus` with the members connected to it.
    """

    def __init__(self, url: str, server: ChatServer) -> None:
        self.url = url
        self.server = server
        self.local = LocalBus(server)
        self.lost = False
        self.redis: Any = None
        self._tasks: list[asyncio.Task] = []

    @property
    def _proc_key(self) -> str:
        return f"vcm:chat:proc:{self.server.process}"

    async def start(self) -> None:
        import redis.asyncio as aioredis

        self.redis = aioredis.from_url(self.url, decode_responses=True, socket_connect_timeout=3,
                                       health_check_interval=5)
        await self.redis.ping()  # a server given Redis that it cannot reach does not start
        await self.redis.set(self._proc_key, "1", ex=HEARTBEAT_TTL_S)
        for room in self.server.rooms:
            known = self.server.history.last_seq(room)
            current = int(await self.redis.get(f"vcm:chat:seq:{room}") or 0)
            if current < known:
                await self.redis.set(f"vcm:chat:seq:{room}", known)
            await self._load_members(room)
        pubsub = self.redis.pubsub()
        await pubsub.subscribe(CHANNEL)
        self._tasks = [asyncio.create_task(self._listen(pubsub)), asyncio.create_task(self._beat())]
        log.info("sharing rooms through Redis at %s as process %s", self.url, self.server.process)

    async def _load_members(self, room: str) -> None:
        from vcm_chat.server import Member

        for name, raw in (await self.redis.hgetall(f"vcm:chat:members:{room}")).items():
            record = json.loads(raw)
            if record["process"] != self.server.process and await self.redis.exists(
                    f"vcm:chat:proc:{record['process']}"):
                self.server.members[room][name] = Member.remote(room, record, record["process"])

    async def stop(self) -> None:
        for task in self._tasks:
            task.cancel()
        if self.redis is not None and not self.lost:
            try:
                await self.redis.delete(self._proc_key)
                await self.redis.aclose()
            except Exception as exc:  # noqa: BLE001 - shutting down either way
                log.info("Redis at %s did not take the goodbye: %s", self.url, exc)

    async def _beat(self) -> None:
        while True:
            await asyncio.sleep(HEARTBEAT_S)
            try:
                await self.redis.set(self._proc_key, "1", ex=HEARTBEAT_TTL_S)
            except Exception as exc:  # noqa: BLE001 - any failure of Redis means going it alone
                await self._lose(exc)
                return

    async def _listen(self, pubsub: Any) -> None:
        try:
            async for msg in pubsub.listen():
                if msg.get("type") != "message":
                    continue
                event = json.loads(msg["data"])
                await self.server.deliver(event["room"], event["frame"], event["audience"], event.get("exclude"))
        except asyncio.CancelledError:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure of Redis means going it alone
            await self._lose(exc)

    async def _lose(self, exc: BaseException) -> None:
        if self.lost:
            return
        self.lost = True
        await self.server.notify(f"Redis at {self.url} is unreachable ({type(exc).__name__}: {exc}); this process "
                                 "carries on alone: members on other processes are out of reach until it is back")
        for room, members in self.server.members.items():
            for name in [n for n, m in members.items() if m.ws is None]:
                del members[name]
                await self.server.deliver(room, {"type": "presence", "event": "leave", "name": name}, None)

    async def _try(self, call: Callable[..., Awaitable[Any]], *args: Any) -> Any:
        """``await call(*args)`` on Redis, or None once Redis is lost (this call losing it too)."""
        if self.lost:
            return None
        try:
            return await call(*args)
        except Exception as exc:  # noqa: BLE001 - any failure of Redis means going it alone
            await self._lose(exc)
            return None

    async def _claim(self, member: Member) -> bool:
        key = f"vcm:chat:members:{member.room}"
        if await self.redis.hsetnx(key, member.name, json.dumps(member.record())):
            return True
        other = json.loads(await self.redis.hget(key, member.name) or "{}")
        if other and not await self.redis.exists(f"vcm:chat:proc:{other['process']}"):
            await self.redis.hset(key, member.name, json.dumps(member.record()))  # its process died
            return True
        return False

    async def claim(self, member: Member) -> bool:
        found = await self._try(self._claim, member)
        return True if found is None else bool(found)

    async def release(self, member: Member) -> None:
        await self._try(self.redis.hdel, f"vcm:chat:members:{member.room}", member.name)

    async def update(self, member: Member) -> None:
        await self._try(self.redis.hset, f"vcm:chat:members:{member.room}", member.name, json.dumps(member.record()))

    async def next_seq(self, room: str) -> int:
        found = await self._try(self.redis.incr, f"vcm:chat:seq:{room}")
        return await self.local.next_seq(room) if found is None else int(found)

    async def last_seq(self, room: str) -> int:
        found = await self._try(self.redis.get, f"vcm:chat:seq:{room}")
        return await self.local.last_seq(room) if self.lost else int(found or 0)

    async def publish(self, room: str, frame: dict[str, Any], audience: list[str] | None,
                      exclude: str | None = None) -> None:
        event = json.dumps({"room": room, "frame": frame, "audience": audience, "exclude": exclude},
                           separators=(",", ":"))
        if await self._try(self.redis.publish, CHANNEL, event) is None:
            await self.local.publish(room, frame, audience, exclude)
