"""The recipe step ``chat.rooms``: where in the city the chat rooms are, and their seats.

A room is a place (a table, a square or a street) at a position of the scene. The step
adds what marks it (a table, a paving disc or a strip of pavement), and records each
room's seats and hearing rule in ``scene.extras["chat_rooms"]``, where ``vcm chat
serve`` reads them. A recipe without the step gets one room, ``lobby``, at its origin.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, ClassVar

import numpy as np

from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.geometry.extrude import Footprints, extrude
from vcm_core.params import Param, Schema
from vcm_core.scene import Node, Scene

#: How a room's members sit or stand.
LAYOUTS = ("table", "square", "street")
#: Who hears a message: everyone in the room, or those within ``radius_m`` of the speaker.
HEARING = ("room", "near")
#: Material IDs of the marks.
TABLE_MATERIAL, PAVING_MATERIAL = 40, 41
#: The eye height of a seated member and of a standing one (metres above the ground).
SEATED_EYE_M, STANDING_EYE_M = 1.2, 1.6

ROOM = Schema(
    name=Param("str", help="the room's name, as clients join it"),
    position=Param("list", [0.0, 0.0], "[east, north] of the room's centre in metres from the scene origin",
                   item=Param("float"), length=2),
    ground_m=Param("float", 0.0, "height of the ground there", unit="m", min=-500, max=9000),
    layout=Param("choice", "table", "table: seats around a table; square: a ring of standing places; "
                 "street: two rows facing each other", choices=LAYOUTS),
    seats=Param("int", 6, "places in the room", min=2, max=1000),
    hearing=Param("choice", "room", "room: every member hears every message; near: only members within "
                  "radius_m of the speaker", choices=HEARING),
    radius_m=Param("float", 8.0, "with hearing: near, how far a voice carries", unit="m", min=0.5, max=500),
)


@dataclass(frozen=True)
class Seat:
    """A place in a room: where the eyes are (ENU metres) and which way the face looks."""

    position: tuple[float, float, float]
    facing_deg: float


@dataclass(frozen=True)
class Room:
    """A chat room as the server keeps it."""

    name: str
    layout: str = "table"
    hearing: str = "room"
    radius_m: float = 8.0
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    seats: list[Seat] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Room:
        seats = [Seat(tuple(s["position"]), float(s["facing_deg"])) for s in data["seats"]]
        return cls(data["name"], data["layout"], data["hearing"], float(data["radius_m"]), tuple(data["centre"]),
                   seats)


def seats_of(layout: str, count: int, centre: tuple[float, float], ground: float) -> list[Seat]:
    """The places of a room: round a table (seated, 1.1 m out), in a ring on a square
    (standing, 3 m out) or in two facing rows along a street (standing, 2 m apart)."""
    cx, cy = centre
    if layout == "street":
        rows = []
        for k in range(count):
            side = 1.0 if k % 2 == 0 else -1.0
            along = (k // 2 - (count - 1) / 4.0) * 2.0
            # the north row looks south, the south row north
            rows.append(Seat((cx + along, cy + side * 1.5, ground + STANDING_EYE_M), 180.0 if side > 0 else 0.0))
        return rows
    radius, eye = (1.1, SEATED_EYE_M) if layout == "table" else (3.0, STANDING_EYE_M)
    out = []
    for k in range(count):
        a = 2.0 * math.pi * k / count
        e, n = cx + radius * math.sin(a), cy + radius * math.cos(a)  # clockwise from north
        facing = (math.degrees(a) + 180.0) % 360.0  # towards the centre
        out.append(Seat((round(e, 6), round(n, 6), ground + eye), round(facing, 6)))
    return out


def _disc(radius: float, corners: int = 24) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * np.pi, corners, endpoint=False)
    return np.column_stack([np.cos(a), np.sin(a)]) * radius


class Rooms(SceneGenerator):
    """Chat rooms in the city: a table, a square or a street each, with its seats."""

    name = "chat.rooms"
    params: ClassVar[Schema] = Schema(
        rooms=Param("list", help="the rooms", item=Param("mapping", fields=ROOM)),
    )

    @classmethod
    def check(cls, options: dict[str, Any]) -> list:
        from vcm_core.params import Issue, repeated_names

        rooms = options.get("rooms") or []
        blank = [Issue(("rooms", k, "name"), "a room needs a name for clients to join it by")
                 for k, room in enumerate(rooms) if isinstance(room.get("name"), str) and not room["name"].strip()]
        return blank + repeated_names(rooms, "rooms", "room")

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        rooms = self.options["rooms"]
        if not rooms:
            raise InputError(f"{self.name}: give at least one room")
        scene.material(TABLE_MATERIAL, "table", color=(0.45, 0.3, 0.18, 1.0))
        scene.material(PAVING_MATERIAL, "paving", color=(0.62, 0.6, 0.56, 1.0))
        kept = []
        for spec in rooms:
            e, n = (float(v) for v in spec["position"][:2])
            ground = float(spec["ground_m"])
            seats = seats_of(spec["layout"], spec["seats"], (e, n), ground)
            room = Room(spec["name"], spec["layout"], spec["hearing"], float(spec["radius_m"]), (e, n, ground), seats)
            scene.add(self._mark(room))
            kept.append(room.as_dict())
            ctx.count("rooms")
            ctx.count("seats", len(seats))
        scene.extras["chat_rooms"] = kept

    @staticmethod
    def _mark(room: Room) -> Node:
        """A table 0.75 m high, a paving disc or a strip of pavement, 5 cm high."""
        e, n, ground = room.centre
        if room.layout == "table":
            ring, top, material = _disc(0.8), 0.75, TABLE_MATERIAL
        elif room.layout == "square":
            ring, top, material = _disc(4.0), 0.05, PAVING_MATERIAL
        else:
            half = max(abs(s.position[0] - e) for s in room.seats) + 1.5
            ring = np.array([[-half, -2.5], [half, -2.5], [half, 2.5], [-half, 2.5]])
            top, material = 0.05, PAVING_MATERIAL
        solid = extrude(Footprints.from_rings([[ring + (e, n)]]), np.array([ground]), np.array([ground + top]))
        return Node(f"chat_room_{room.name}", solid.primitives(0, material, material), kind="chat_room",
                    metadata={"room": room.name, "layout": room.layout, "seats": len(room.seats)})


def rooms_of(scene: Scene) -> list[Room]:
    """The rooms a scene's ``chat.rooms`` step recorded, or one table, ``lobby``, at its origin."""
    found = scene.extras.get("chat_rooms")
    if found:
        return [Room.from_dict(r) for r in found]
    return [Room("lobby", "table", "room", 8.0, (0.0, 0.0, 0.0), seats_of("table", 8, (0.0, 0.0), 0.0))]
