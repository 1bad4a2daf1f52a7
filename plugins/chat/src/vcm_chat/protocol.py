"""The chat protocol: JSON frames over a WebSocket, version :data:`VERSION`.

``docs/chat-protocol.md`` documents every frame; this module checks the frames a
client sends (:func:`parse`) and makes the error frames. A malformed frame gets an
error frame naming what is wrong, never a dropped connection or a server error.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

#: The protocol's version: a client's ``join`` names it, and the server refuses others.
VERSION = 1
#: The longest message text, in characters.
MAX_TEXT = 1000
#: The longest frame a client may send, in bytes.
MAX_FRAME_BYTES = 8192
#: The longest display name, in characters.
MAX_NAME = 32
#: Messages a connection may send: a burst of RATE_BURST, then RATE_PER_S a second.
RATE_BURST, RATE_PER_S = 8, 2.0
#: How many earlier messages a joining client gets.
HISTORY = 50

#: The look options a client may give its head (the face plugin's, with their ranges).
LOOK_RANGES = {"skin_tone": (0, 5), "width": (0.5, 2.0), "height": (0.5, 2.0), "jaw_width": (0.5, 2.0),
               "eye_spacing": (0.5, 2.0), "brow_height": (0.5, 2.0)}

CLIENT_TYPES = ("join", "say", "typing", "move", "ping")


class ProtocolError(ValueError):
    """A frame the server refuses: ``code`` names the kind, the message says what to fix."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code


@dataclass(frozen=True)
class Join:
    room: str
    name: str
    look: dict[str, Any]
    seat: int | None
    token: str | None
    since: int | None


def error_frame(code: str, message: str, **extra: Any) -> dict[str, Any]:
    return {"type": "error", "code": code, "message": message, **extra}


def parse(raw: str | bytes) -> dict[str, Any]:
    """A client's frame as a dict with a known ``type``, its fields checked (ProtocolError if not)."""
    size = len(raw.encode() if isinstance(raw, str) else raw)
    if size > MAX_FRAME_BYTES:
        raise ProtocolError("too_large", f"frames are at most {MAX_FRAME_BYTES} bytes; this one has {size}")
    try:
        frame = json.loads(raw)
    except (ValueError, UnicodeDecodeError) as exc:
        raise ProtocolError("bad_json", f"not JSON: {exc}") from None
    if not isinstance(frame, dict):
        raise ProtocolError("bad_frame", "a frame is a JSON object")
    kind = frame.get("type")
    if kind not in CLIENT_TYPES:
        raise ProtocolError("bad_type", f"unknown frame type {kind!r}; known: {', '.join(CLIENT_TYPES)}")
    if kind == "say":
        text = frame.get("text")
        if not isinstance(text, str) or not text.strip():
            raise ProtocolError("bad_frame", "say needs a non-empty text")
        if len(text) > MAX_TEXT:
            raise ProtocolError("too_long", f"messages are at most {MAX_TEXT} characters; this one has {len(text)}")
        to = frame.get("to")
        if to is not None and not isinstance(to, str):
            raise ProtocolError("bad_frame", "say.to is a member's name or null")
        if frame.get("id") is not None and not isinstance(frame["id"], str | int):
            raise ProtocolError("bad_frame", "say.id is a string or a number")
    elif kind == "typing":
        if not isinstance(frame.get("on"), bool):
            raise ProtocolError("bad_frame", "typing needs on: true or false")
    elif kind == "move":
        if not isinstance(frame.get("seat"), int) or isinstance(frame.get("seat"), bool):
            raise ProtocolError("bad_frame", "move needs seat: an integer")
    return frame


def parse_join(frame: dict[str, Any]) -> Join:
    """The fields of a ``join`` frame, checked."""
    if frame.get("v") != VERSION:
        raise ProtocolError("bad_version", f"this server speaks protocol version {VERSION}; the join said "
                            f"{frame.get('v')!r}")
    room, name = frame.get("room"), frame.get("name")
    if not isinstance(room, str) or not room:
        raise ProtocolError("bad_frame", "join needs a room")
    if not isinstance(name, str) or not name.strip() or len(name) > MAX_NAME or not name.isprintable():
        raise ProtocolError("bad_name", f"a name is 1 to {MAX_NAME} printable characters")
    look = frame.get("look") or {}
    if not isinstance(look, dict):
        raise ProtocolError("bad_frame", "join.look is an object")
    checked: dict[str, Any] = {}
    seed = look.get("seed")
    if seed is not None:
        if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2**31:
            raise ProtocolError("bad_look", "look.seed is an integer from 0 to 2^31 - 1")
        checked["seed"] = seed
    for key, (lo, hi) in LOOK_RANGES.items():
        value = look.get(key)
        if value is None:
            continue
        if not isinstance(value, int | float) or isinstance(value, bool) or not lo <= value <= hi:
            raise ProtocolError("bad_look", f"look.{key} is a number from {lo} to {hi}")
        checked[key] = int(value) if key == "skin_tone" else float(value)
    unknown = set(look) - {"seed", *LOOK_RANGES}
    if unknown:
        raise ProtocolError("bad_look", f"unknown look option(s) {', '.join(sorted(unknown))}; known: seed, "
                            + ", ".join(LOOK_RANGES))
    seat, token, since = frame.get("seat"), frame.get("token"), frame.get("since")
    if seat is not None and (not isinstance(seat, int) or isinstance(seat, bool)):
        raise ProtocolError("bad_frame", "join.seat is an integer")
    if token is not None and not isinstance(token, str):
        raise ProtocolError("bad_frame", "join.token is the string a welcome gave")
    if since is not None and (not isinstance(since, int) or isinstance(since, bool) or since < 0):
        raise ProtocolError("bad_frame", "join.since is the last sequence number received")
    return Join(room, name.strip(), checked, seat, token, since)


class RateLimit:
    """A token bucket: :data:`RATE_BURST` messages at once, then :data:`RATE_PER_S` a second."""

    def __init__(self, burst: int = RATE_BURST, per_s: float = RATE_PER_S) -> None:
        self.burst, self.per_s = burst, per_s
        self.tokens = float(burst)
        self.stamp: float | None = None

    def allow(self, now: float) -> bool:
        if self.stamp is not None:
            self.tokens = min(float(self.burst), self.tokens + (now - self.stamp) * self.per_s)
        self.stamp = now
        if self.tokens >= 1.0:
            self.tokens -= 1.0
            return True
        return False

    def wait_s(self) -> float:
        """How long until the next message is allowed."""
        return max(0.0, (1.0 - self.tokens) / self.per_s)
