"""Two server processes sharing rooms through Redis (Debian's redis-server, started by
the test): members, sequence numbers and messages cross between them; without Redis
each carries on with its own members, and says so."""

from __future__ import annotations

import asyncio

import pytest
from chat_helpers import Server

from vcm_chat.client import ChatClient, ChatError


def run(coro):
    return asyncio.run(asyncio.wait_for(coro, 90))


@pytest.fixture
def pair(chat_work, tmp_path, redis_url):
    url, redis = redis_url
    db = tmp_path / "shared.sqlite"  # one history, as processes on one machine share it
    one, two = Server(chat_work, db, url), Server(chat_work, db, url)
    one.start()
    two.start()
    yield one, two, redis
    one.stop()
    two.stop()


def test_members_on_two_processes_meet_in_one_room(pair):
    one, two, _ = pair

    async def scene():
        async with ChatClient(one.ws, "lobby", "Ann") as ann:
            async with ChatClient(two.ws, "lobby", "Bob") as bob:
                assert [m["name"] for m in bob.welcome["members"]] == ["Ann"]
                assert (await ann.next("presence"))["name"] == "Bob"
                with pytest.raises(ChatError, match="name_taken"):
                    await ChatClient(two.ws, "lobby", "Ann").connect()
                await ann.say("Hello from the first process!")
                heard = await bob.next("message")
                await bob.say("And back from the second.")
                back = await ann.next("message")
                back = await ann.next("message") if back["from"] == "Ann" else back
            async with ChatClient(one.ws, "lobby", "Cy") as cy:
                history = [m["text"] for m in cy.welcome["history"]]
            return heard, back, history

    heard, back, history = run(scene())
    assert heard["seq"] == 1 and heard["from"] == "Ann" and heard["analysis"]["emotion"] is None
    assert back["seq"] == 2 and back["from"] == "Bob"
    assert history == ["Hello from the first process!", "And back from the second."]


def test_without_redis_each_process_carries_on_alone(pair):
    one, two, redis = pair

    async def scene():
        async with ChatClient(one.ws, "lobby", "Ann") as ann, ChatClient(one.ws, "lobby", "Cy") as cy, \
                ChatClient(two.ws, "lobby", "Bob") as bob:
            await ann.say("Before Redis goes.")
            assert (await bob.next("message"))["seq"] == 1
            redis.kill()
            redis.wait(5)
            await ann.say("Is anyone still there?")
            while (frame := await cy.next_frame(timeout=15)).get("text") != "Is anyone still there?":
                pass
            notice = next((f for f in [frame, *drain(ann)] if f["type"] == "notice"), None) or \
                await ann.next("notice", timeout=15)
            return frame, notice

    def drain(client):
        out = []
        while not client.inbox.empty():
            out.append(client.inbox.get_nowait())
        return out

    frame, notice = run(scene())
    assert frame["text"] == "Is anyone still there?" and frame["seq"] == 2
    assert "Redis" in notice["message"] and "unreachable" in notice["message"]
    assert "unreachable" in one.output()
