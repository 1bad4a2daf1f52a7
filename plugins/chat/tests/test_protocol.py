"""The protocol's checks of client frames, the rate limit, and the keyframe sampling the
page shares with the server."""

from __future__ import annotations

import json

import pytest

from vcm_chat import protocol
from vcm_chat.protocol import ProtocolError, RateLimit, parse, parse_join
from vcm_chat.speech import Voices, rig_table, silent_keyframes, weights_at


@pytest.mark.parametrize(("raw", "code"), [
    ("{", "bad_json"), ("[]", "bad_frame"), ('{"type": "dance"}', "bad_type"),
    ('{"type": "say", "text": 3}', "bad_frame"), ('{"type": "say", "text": "hi", "to": 5}', "bad_frame"),
    (json.dumps({"type": "say", "text": "a" * (protocol.MAX_TEXT + 1)}), "too_long"),
    ('{"type": "move", "seat": true}', "bad_frame"), ("x" * (protocol.MAX_FRAME_BYTES + 1), "too_large"),
])
def test_malformed_frames_are_named(raw, code):
    with pytest.raises(ProtocolError) as exc:
        parse(raw)
    assert exc.value.code == code


def test_a_join_is_checked_field_by_field():
    join = parse_join({"type": "join", "v": 1, "room": "lobby", "name": " Ann ", "look": {"seed": 7, "skin_tone": 2}})
    assert join.name == "Ann" and join.look == {"seed": 7, "skin_tone": 2} and join.since is None
    for bad, code in (({"v": 0}, "bad_version"), ({"name": "a" * 40}, "bad_name"), ({"name": "a\nb"}, "bad_name"),
                      ({"look": {"width": 3}}, "bad_look"), ({"look": {"hat": 1}}, "bad_look"),
                      ({"since": -1}, "bad_frame")):
        with pytest.raises(ProtocolError) as exc:
            parse_join({"type": "join", "v": 1, "room": "lobby", "name": "Ann", **bad})
        assert exc.value.code == code, bad


def test_the_rate_limit_allows_a_burst_then_its_rate():
    rate = RateLimit(burst=3, per_s=2.0)
    assert [rate.allow(0.0) for _ in range(4)] == [True, True, True, False]
    assert rate.wait_s() == pytest.approx(0.5)
    assert rate.allow(0.5) and not rate.allow(0.5)


def test_each_speaker_keeps_a_mood_of_their_own():
    voices = Voices()
    voices.speak("lobby/Ann", "I am so sad and lonely.", 1)
    ann, _ = voices.speak("lobby/Ann", "The bus is late.", 1)
    bob, _ = voices.speak("lobby/Bob", "The bus is late.", 2)
    assert ann["mood"]["emotion"] == "sad" and bob["mood"]["emotion"] is None


def test_a_message_with_nothing_to_say_still_shows_its_emotion():
    analysis, keys = Voices().speak("lobby/Ann", ":-)", 1)
    assert keys["visemes"] == [] and keys["duration"] > 0
    if analysis["emotion"]:
        assert keys["expressions"][analysis["emotion"]]
    quiet = silent_keyframes({"emotion": "happy", "intensity": 3})
    assert weights_at(quiet, rig_table(), 0.3)["mouthSmileLeft"] > 0.3
