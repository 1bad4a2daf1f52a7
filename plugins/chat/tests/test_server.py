"""The server through its protocol, with the package's Python client: joining, messages
with their analysis and keyframes, history, reconnection across a restart, private and
near hearing, and every refusal (names, sizes, rates, frames, origins, paths)."""

from __future__ import annotations

import asyncio
import json
import urllib.error

import aiohttp
import pytest
from chat_helpers import fetch

from vcm_chat.client import ChatClient, ChatError
from vcm_chat.speech import weights_at


def run(coro):
    return asyncio.run(asyncio.wait_for(coro, 60))


def test_a_message_reaches_the_room_with_its_analysis_and_keyframes(server):
    async def talk():
        async with ChatClient(server.ws, "lobby", "Ann", look={"seed": 3}) as ann, \
                ChatClient(server.ws, "lobby", "Bob", look={"seed": 4, "skin_tone": 4}) as bob:
            assert [m["name"] for m in bob.welcome["members"]] == ["Ann"]
            joined = await ann.next("presence")
            assert joined["event"] == "join" and joined["name"] == "Bob" and joined["seat"] == 1
            ident = await ann.say("I am so happy to see you!")
            heard, echo = await bob.next("message"), await ann.next("message")
            return bob.welcome, ident, heard, echo

    welcome, ident, heard, echo = run(talk())
    assert welcome["v"] == 1 and welcome["room"]["name"] == "lobby" and len(welcome["room"]["seats"]) == 6
    assert heard == echo and heard["id"] == ident and heard["seq"] == 1 and heard["from"] == "Ann"
    assert heard["analysis"]["emotion"] == "happy" and heard["analysis"]["intensity"] == 3
    assert "exclamation+1" in heard["analysis"]["rules"]
    keys = heard["keyframes"]
    assert keys["duration"] > 1.0 and keys["visemes"] and keys["expressions"]["happy"]
    # Played as the page plays it: smiling while speaking, the mouth moving.
    during = weights_at(keys, welcome["rig"], keys["speech"][0] + 0.5)
    assert during["mouthSmileLeft"] > 0.3 and any(k.startswith("viseme_") for k in during)


def test_a_question_moves_the_mouth_but_not_the_expression(server):
    async def ask():
        async with ChatClient(server.ws, "lobby", "Cy") as cy:
            await cy.say("Are you happy?")
            return cy.welcome["rig"], await cy.next("message")

    rig, message = run(ask())
    assert message["analysis"]["emotion"] is None and "question" in message["analysis"]["rules"]
    keys = message["keyframes"]
    for t in (keys["speech"][0] + 0.2, keys["speech"][1] - 0.1):
        w = weights_at(keys, rig, t)
        assert w.get("mouthSmileLeft", 0.0) < 0.05
    assert any(k.startswith("viseme_") for k in weights_at(keys, rig, keys["speech"][0] + 0.3))


def test_a_joining_member_gets_the_recent_history_and_presence_is_kept(server):
    async def scene():
        async with ChatClient(server.ws, "lobby", "Ann") as ann:
            await ann.say("First.")
            await ann.say("Second!")
            await ann.next("message")
            await ann.next("message")
            async with ChatClient(server.ws, "lobby", "Dee") as dee:
                history = [m["text"] for m in dee.welcome["history"]]
                seq = dee.welcome["seq"]
            left = await ann.next("presence")
            left = await ann.next("presence") if left["event"] == "join" else left
            return history, seq, left

    history, seq, left = run(scene())
    assert history == ["First.", "Second!"] and seq == 2
    assert left == {"type": "presence", "event": "leave", "name": "Dee"}


def test_clients_reconnect_across_a_server_restart_without_losing_or_repeating_messages(server):
    async def scene():
        ann = ChatClient(server.ws, "lobby", "Ann", reconnect=True)
        bob = ChatClient(server.ws, "lobby", "Bob", reconnect=True)
        await ann.connect()
        await bob.connect()
        await ann.say("Before the restart.")
        first = await bob.next("message")
        await asyncio.to_thread(server.restart)
        await asyncio.wait_for(ann.connected.wait(), 30)
        await asyncio.wait_for(bob.connected.wait(), 30)
        await asyncio.sleep(0.3)
        replayed = list(bob.welcome["history"])
        await ann.say("After it.")
        second = await bob.next("message")
        await ann.close()
        await bob.close()
        return first, replayed, second, bob

    first, replayed, second, bob = run(scene())
    assert first["seq"] == 1 and second["seq"] == 2 and second["text"] == "After it."
    assert replayed == []  # the reconnecting join said what it had: nothing is sent twice
    assert bob.seen == {1, 2}


def test_a_reconnection_gets_what_it_missed(server):
    async def scene():
        async with ChatClient(server.ws, "lobby", "Ann") as ann:
            bob = ChatClient(server.ws, "lobby", "Bob", reconnect=True)
            await bob.connect()
            await ann.say("One.")
            await bob.next("message")
            await bob._ws.close()  # dropped; while it is away:
            await ann.say("Two.")
            await ann.say("Three.")
            await asyncio.sleep(0.5)
            await asyncio.wait_for(bob.connected.wait(), 20)
            got = [(await bob.next("message"))["text"] for _ in range(2)]
            await bob.close()
            return got, bob.seen

    got, seen = run(scene())
    assert got == ["Two.", "Three."] and seen == {1, 2, 3}


def test_private_messages_reach_only_the_two(server):
    async def scene():
        async with ChatClient(server.ws, "lobby", "Ann") as ann, ChatClient(server.ws, "lobby", "Bob") as bob, \
                ChatClient(server.ws, "lobby", "Cy") as cy:
            await ann.say("Just between us.", to="Bob")
            await ann.say("Hello all.")
            to_bob = await bob.next("message")
            cy_first = await cy.next("message")
            async with ChatClient(server.ws, "lobby", "Dee") as dee:
                dee_history = [m["text"] for m in dee.welcome["history"]]
            await ann.say("Hello?", to="Nobody")
            assert (await ann.next("error"))["code"] == "unknown_member"
            return to_bob, cy_first, dee_history

    to_bob, cy_first, dee_history = run(scene())
    assert to_bob["text"] == "Just between us." and to_bob["to"] == "Bob"
    assert cy_first["text"] == "Hello all." and dee_history == ["Hello all."]


def test_in_a_near_room_only_those_within_reach_hear(server):
    async def scene():
        # The plaza: 8 places on a 3 m ring, voices carry 4 m. Seats 0 and 1 are 2.3 m
        # apart; seat 4 is across the ring, 6 m away.
        async with ChatClient(server.ws, "plaza", "Ann", seat=0) as ann, \
                ChatClient(server.ws, "plaza", "Bob", seat=1) as bob, \
                ChatClient(server.ws, "plaza", "Cy", seat=4) as cy:
            await ann.say("Can you hear me?")
            await bob.next("message")
            with pytest.raises(asyncio.TimeoutError):
                await cy.next("message", timeout=1.0)
            await cy.send({"type": "move", "seat": 7})  # beside Ann now
            await ann.say("And now?")
            return (await cy.next("message"))["text"]

    assert run(scene()) == "And now?"


def test_refusals_come_as_error_frames_and_the_connection_stays(server):
    async def scene():
        async with ChatClient(server.ws, "lobby", "Ann") as ann:
            with pytest.raises(ChatError, match="name_taken"):
                await ChatClient(server.ws, "lobby", "Ann").connect()
            with pytest.raises(ChatError, match="unknown_room"):
                await ChatClient(server.ws, "attic", "Zed").connect()
            codes = []
            for raw in ("not json", json.dumps([1, 2]), json.dumps({"type": "shout"}),
                        json.dumps({"type": "say", "text": "x" * 1001}), json.dumps({"type": "say", "text": "  "}),
                        json.dumps({"type": "typing", "on": "yes"}), "x" * 9000):
                await ann._ws.send_str(raw)
                codes.append((await ann.next("error"))["code"])
            for _ in range(12):
                await ann.say("Again and again.")
            limited = await ann.next("error")
            await ann.send({"type": "ping"})
            while (pong := await ann.next_frame())["type"] != "pong":
                assert pong["type"] in ("message", "error")
            return codes, limited, pong

    codes, limited, pong = run(scene())
    assert codes == ["bad_json", "bad_frame", "bad_type", "too_long", "bad_frame", "bad_frame", "too_large"]
    assert limited["code"] == "rate_limited" and "slow down" in limited["message"]
    assert pong["type"] == "pong"


def test_a_bad_join_is_refused_with_what_to_fix(server):
    async def join(frame):
        async with aiohttp.ClientSession() as s, s.ws_connect(server.ws) as ws:
            await ws.send_str(json.dumps(frame))
            return json.loads((await ws.receive()).data)

    base = {"type": "join", "v": 1, "room": "lobby", "name": "Eve"}
    assert run(join({**base, "v": 2}))["code"] == "bad_version"
    assert run(join({**base, "name": ""}))["code"] == "bad_name"
    assert run(join({**base, "look": {"skin_tone": 9}}))["code"] == "bad_look"
    assert run(join({"type": "say", "text": "hi"}))["code"] == "not_joined"


def test_a_page_of_another_origin_cannot_open_the_socket(server):
    async def connect(origin):
        async with aiohttp.ClientSession() as s, s.ws_connect(server.ws, headers={"Origin": origin}):
            return True

    with pytest.raises(aiohttp.WSServerHandshakeError) as refused:
        run(connect("http://evil.example"))
    assert refused.value.status == 403
    assert run(connect(server.url))


@pytest.mark.parametrize("path", ["/static/../server.py", "/static/%2e%2e/server.py", "/static/..%2fserver.py",
                                  "/heads/..%2f..%2fchat.sqlite", "/static/vendor/../../cli.py"])
def test_files_are_served_only_from_the_web_folder(server, path):
    import http.client

    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=5)
    conn.request("GET", path)
    response = conn.getresponse()
    assert response.status in (403, 404), path
    assert b"import" not in response.read()


def test_the_page_the_world_and_the_heads_are_served(server):
    page = fetch(server.url + "/").decode()
    assert '<script type="module" src="/static/chat.js">' in page and "/static/vendor/three.module.js" in page
    world = fetch(server.url + "/world.glb")
    assert world[:4] == b"glTF"

    async def head():
        async with ChatClient(server.ws, "lobby", "Ann", look={"seed": 9}) as ann:
            return ann.welcome["you"]["head"]

    info = run(head())
    glb = fetch(server.url + info["url"])
    assert glb[:4] == b"glTF" and 0.05 < info["eye_m"] < 0.3
    with pytest.raises(urllib.error.HTTPError):
        fetch(server.url + "/heads/0000000000000000.glb")
