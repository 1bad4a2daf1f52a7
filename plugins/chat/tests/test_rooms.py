"""The ``chat.rooms`` step: the generator contract, the seats of each layout, and a
recipe that names a room twice."""

from __future__ import annotations

import math

import pytest

from vcm_chat.rooms import rooms_of, seats_of
from vcm_core.recipe import RecipeError, load_recipe
from vcm_core.registry import Registry
from vcm_core.scene import Scene
from vcm_core.testing import GeneratorContract


class TestRooms(GeneratorContract):
    component = "chat.rooms"
    location = (60.17, 24.94)

    def valid_params(self, tmp_path):
        return {"rooms": [{"name": "lobby"}, {"name": "plaza", "position": [0, -30], "layout": "square"},
                          {"name": "street", "position": [30, 0], "layout": "street", "seats": 7}]}


def test_seats_face_their_room():
    table = seats_of("table", 4, (10.0, 5.0), 2.0)
    assert [s.facing_deg for s in table] == [180.0, 270.0, 0.0, 90.0]  # each looks at the middle
    assert all(math.dist(s.position[:2], (10.0, 5.0)) == pytest.approx(1.1) for s in table)
    assert {s.position[2] for s in table} == {2.0 + 1.2}  # seated eyes
    street = seats_of("street", 4, (0.0, 0.0), 0.0)
    assert [s.facing_deg for s in street] == [180.0, 0.0, 180.0, 0.0]  # two rows, face to face
    assert {round(s.position[1], 6) for s in street} == {1.5, -1.5}


def test_a_scene_without_rooms_gets_a_lobby():
    (lobby,) = rooms_of(Scene())
    assert lobby.name == "lobby" and len(lobby.seats) == 8


def test_a_room_named_twice_is_a_recipe_error(tmp_path):
    recipe = tmp_path / "r.yaml"
    recipe.write_text("vcm: 1\nscene: {name: t, location: {lat: 60.17, lon: 24.94}}\nsteps:\n"
                      "  - use: chat.rooms\n    with:\n      rooms:\n        - {name: lobby}\n"
                      "        - {name: lobby, position: [5, 5]}\noutputs: []\n")
    with pytest.raises(RecipeError) as exc:
        load_recipe(recipe, Registry())
    assert "room 'lobby' is named twice" in str(exc.value) and "r.yaml:" in str(exc.value)


@pytest.mark.parametrize("room,message", [
    ("{name: '  '}", "a room needs a name for clients to join it by"),
    ("{name: plaza, position: [5]}", "must have 2 entries, got 1"),
])
def test_a_room_no_one_could_find_is_a_recipe_error(tmp_path, room, message):
    from vcm_core.testing import recipe_error

    text = recipe_error(tmp_path, f"- use: chat.rooms\n  with: {{rooms: [{room}]}}")
    assert message in text and "r.yaml:5:" in text
