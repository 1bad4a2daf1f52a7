"""A small Python client of the chat protocol, for bots, load tests and the test suite.

::

    async with ChatClient("ws://127.0.0.1:8000/ws", "lobby", "Ann", look={"seed": 3}) as ann:
        await ann.say("I am so happy to see you!")
        message = await ann.next("message")

Frames arrive in ``inbox`` in order; ``next(type)`` waits for the next of a type. With
``reconnect=True`` a dropped connection is opened again and the join sends the last
sequence number received, so the server sends what was missed and nothing twice.
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
from typing import Any

import aiohttp
import orjson

from vcm_chat.protocol import VERSION


class ChatError(RuntimeError):
    """The server refused something (its error frame's code and message)."""

    def __init__(self, frame: dict[str, Any]) -> None:
        super().__init__(f"{frame.get('code')}: {frame.get('message')}")
        self.frame = frame


class ChatClient:
    def __init__(self, url: str, room: str, name: str, *, look: dict[str, Any] | None = None,
                 seat: int | None = None, reconnect: bool = False, origin: str | None = None) -> None:
        self.url, self.room, self.name = url, room, name
        self.look, self.seat = look or {}, seat
        self.reconnect, self.origin = reconnect, origin
        self.welcome: dict[str, Any] = {}
        self.inbox: asyncio.Queue[dict[str, Any]] = asyncio.Queue()
        self.seen: set[int] = set()  # sequence numbers received, so none is handed on twice
        self.last_seq = 0
        self.token: str | None = None
        self._ids = itertools.count(1)
        self._session: aiohttp.ClientSession | None = None
        self._ws: aiohttp.ClientWebSocketResponse | None = None
        self._reader: asyncio.Task | None = None
        self._closing = False
        self.connected = asyncio.Event()

    async def __aenter__(self) -> ChatClient:
        await self.connect()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    async def connect(self) -> dict[str, Any]:
        """Open the socket and join; return the welcome frame (ChatError if refused)."""
        self._session = self._session or aiohttp.ClientSession()
        try:
            await self._open()
        except BaseException:
            await self._session.close()
            raise
        self._reader = asyncio.create_task(self._read())
        return self.welcome

    async def _open(self) -> None:
        headers = {"Origin": self.origin} if self.origin else None
        assert self._session is not None
        self._ws = await self._session.ws_connect(self.url, headers=headers, heartbeat=20.0)
        join: dict[str, Any] = {"type": "join", "v": VERSION, "room": self.room, "name": self.name,
                                "look": self.look}
        if self.seat is not None:
            join["seat"] = self.seat
        if self.token:
            join["token"] = self.token
        if self.welcome:  # a reconnection: only what was missed
            join["since"] = self.last_seq
        await self._ws.send_str(orjson.dumps(join).decode())
        frame = orjson.loads((await self._ws.receive()).data)
        if frame.get("type") != "welcome":
            await self._ws.close()
            raise ChatError(frame)
        self.welcome = frame
        self.token = frame["you"]["token"]
        self.seat = frame["you"]["seat"]
        for message in frame["history"]:
            self._take(message)
        self.connected.set()

    def _take(self, frame: dict[str, Any]) -> None:
        if frame.get("type") == "message":
            if frame["seq"] in self.seen:
                return
            self.seen.add(frame["seq"])
            self.last_seq = max(self.last_seq, frame["seq"])
        self.inbox.put_nowait(frame)

    async def _read(self) -> None:
        while True:
            assert self._ws is not None
            async for msg in self._ws:
                if msg.type == aiohttp.WSMsgType.TEXT:
                    self._take(orjson.loads(msg.data))
            if self._closing or not self.reconnect:
                return
            self.connected.clear()
            for delay in (0.1, 0.2, 0.5, 1.0, 1.0, 2.0, 2.0, 5.0, 5.0, 5.0, 5.0, 5.0):
                await asyncio.sleep(delay)
                with contextlib.suppress(aiohttp.ClientError, OSError, ChatError):
                    await self._open()
                    break
            else:
                return

    async def send(self, frame: dict[str, Any]) -> None:
        await self.connected.wait()
        assert self._ws is not None
        await self._ws.send_str(orjson.dumps(frame).decode())

    async def say(self, text: str, to: str | None = None) -> str:
        """Send a message; return its id (the message frame that comes back carries it)."""
        ident = f"{self.name}-{next(self._ids)}"
        await self.send({"type": "say", "text": text, "to": to, "id": ident})
        return ident

    async def next(self, kind: str | None = None, timeout: float = 10.0) -> dict[str, Any]:
        """The next frame (of type ``kind``), skipping others; an error frame raises ChatError
        unless errors are what is asked for."""
        async def wait() -> dict[str, Any]:
            while True:
                frame = await self.inbox.get()
                if frame.get("type") == "error" and kind != "error":
                    raise ChatError(frame)
                if kind is None or frame.get("type") == kind:
                    return frame

        return await asyncio.wait_for(wait(), timeout)

    async def next_frame(self, timeout: float = 10.0) -> dict[str, Any]:
        """The next frame of any type, errors included."""
        return await asyncio.wait_for(self.inbox.get(), timeout)

    async def close(self) -> None:
        self._closing = True
        if self._ws is not None:
            await self._ws.close()
        if self._reader is not None:
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await asyncio.wait_for(self._reader, 2.0)
        if self._session is not None:
            await self._session.close()
