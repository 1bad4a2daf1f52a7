"""From a message and its emotion analysis to a performance: lip-sync, emotion and secondary motion.

The analysis is the Emotion Analyser's JSON (``sentences`` with ``start``/``end``
character spans, ``emotion``, ``intensity`` 0-3 and the speaker's ``mood``). The
secondary motion follows the paper: blinks about every 4 s, every 6 s in anger and
every 2 s in extreme states, with jitter, 100-400 ms each and occasional doubles;
random head motion only while speaking; a breath at each sentence end and a gasp
before a sentence of the highest intensity; saccades while speaking, and the gaze
back on the listener when the turn ends. Everything random comes from a seed
derived from the text, so the same message gives the same performance.
"""

from __future__ import annotations

import hashlib
import math
import random
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from vcm_face.controls import EMOTIONS
from vcm_face.phonemes import phonemes, words_of
from vcm_face.visemes import REFERENCE_WPM, base_duration, visemes_of

LEAD_IN_S = 0.35        # silence before the first word (also room for a gasp)
COMMA_PAUSE_S = 0.18
SENTENCE_PAUSE_S = 0.45
TAIL_S = 1.2            # after the last word: the emotion settles, the gaze returns
RAMP_IN_S = 0.35        # an emotion's onset
SETTLE_S = 1.2          # from a sentence's emotion to the speaker's mood
BLINK_MEAN_S = {"normal": 4.0, "anger": 6.0, "extreme": 2.0}
EXTREME_LEVEL = 9.0     # expression level (0-10) counted as an extreme state
LEVEL_OF_INTENSITY = {0: 0.0, 1: 4.0, 2: 7.0, 3: 10.0}


@dataclass(frozen=True)
class Phone:
    phoneme: str
    start: float
    end: float
    word: int  # index into Performance.words


@dataclass(frozen=True)
class VisemeKey:
    """A viseme's articulation: full ``weight`` (0-1) over [start, end], blended at the edges."""

    viseme: str
    start: float
    end: float
    weight: float
    phoneme: str


@dataclass
class Keys:
    """Keys of one control: times (s, ascending) and values (0-10), linear in between."""

    times: list[float] = field(default_factory=list)
    values: list[float] = field(default_factory=list)

    def add(self, t: float, v: float) -> None:
        if self.times and t <= self.times[-1]:
            t = self.times[-1] + 1e-3
        self.times.append(t)
        self.values.append(v)


@dataclass
class Performance:
    """Everything a face does for one message; :mod:`vcm_face.sampling` turns it into frames."""

    text: str
    duration: float
    words: list[tuple[str, float, float, bool]]  # word, start, end, found in the dictionary
    phones: list[Phone]
    visemes: list[VisemeKey]
    expressions: dict[str, Keys]
    blinks: list[tuple[float, float]]  # start, duration
    head: list[tuple[float, float, float, float]]  # time, yaw, pitch, roll (radians)
    breaths: list[tuple[float, str, float]]  # time, "breath" or "gasp", strength 0-1
    gaze: list[tuple[float, tuple[float, float, float]]]  # time, target (head frame, ENU metres)
    speech: tuple[float, float]
    sentences: list[dict[str, Any]]
    listener: tuple[float, float, float]


def explicit_analysis(text: str, emotion: str | None, intensity: int) -> dict[str, Any]:
    """An analysis of ``text`` as one sentence with the given emotion, for use without the analyser."""
    if emotion is not None and emotion not in EMOTIONS:
        raise ValueError(f"unknown emotion {emotion!r}; known: {', '.join(EMOTIONS)}")
    level = int(max(0, min(3, intensity))) if emotion else 0
    mood = {"emotion": emotion, "intensity": float(level)}
    return {"text": text, "emotion": emotion, "intensity": level, "mood": mood,
            "sentences": [{"start": 0, "end": len(text), "text": text, "emotion": emotion, "intensity": level,
                           "mood": mood}]}


PHONEMIZERS = ("cmudict", "espeak")


def keyframe(text: str, analysis: dict[str, Any] | None = None, *, wpm: float = 165.0, seed: int = 0,
             listener: tuple[float, float, float] = (0.0, -1.0, 0.16), phonemizer: str = "cmudict") -> Performance:
    """The performance for ``text``: ``analysis`` from the Emotion Analyser, or neutral when None.

    ``phonemizer`` is ``cmudict`` (the CMU dictionary and letter-to-sound rules, with
    durations from the duration model) or ``espeak`` (espeak-ng's own phonemes and
    timings; it must be installed).
    """
    if not text.strip():
        raise ValueError("nothing to say: the message is empty")
    if wpm <= 0:
        raise ValueError("wpm must be positive")
    if phonemizer not in PHONEMIZERS:
        raise ValueError(f"unknown phonemizer {phonemizer!r}; known: {', '.join(PHONEMIZERS)}")
    analysis = analysis or explicit_analysis(text, None, 0)
    rng = random.Random(int.from_bytes(hashlib.sha256(f"{seed}\0{text}".encode()).digest()[:8], "big"))
    sentences = _sentences(text, analysis)
    speak = _espeak_speech if phonemizer == "espeak" else _dictionary_speech
    words, phones, visemes, spans = speak(text, sentences, wpm)
    if not phones:
        raise ValueError("nothing to say: the message has no pronounceable words")
    for s, (start, _) in zip(sentences, spans):
        if s["intensity"] >= 3:
            s["gasp_at"] = max(0.0, start - 0.3)
    speech = (phones[0].start, phones[-1].end)
    duration = speech[1] + TAIL_S
    expressions = _expression_keys(sentences, spans, duration)
    return Performance(
        text=text, duration=duration, words=words, phones=phones, visemes=visemes,
        expressions=expressions, blinks=_blinks(rng, expressions, duration),
        head=_head_motion(rng, speech, sentences, spans), breaths=_breaths(sentences, spans),
        gaze=_gaze(rng, speech, duration, listener), speech=speech, sentences=sentences, listener=listener)


def _dictionary_speech(text: str, sentences, wpm: float):
    """Words, phones, viseme keys and sentence spans from the CMU dictionary and the duration model."""
    rate = REFERENCE_WPM / wpm
    words, phones, visemes, spans = [], [], [], []
    t = LEAD_IN_S
    for s in sentences:
        s_start = t
        for word, _, b in words_of(text[s["start"]:s["end"]]):
            ph, known = phonemes(word)
            w_start = t
            for p in ph:
                d = base_duration(p) * rate
                weight = 0.75 if p[-1] in "02" else 1.0  # unstressed and secondary-stress vowels open less
                _add_phone(phones, visemes, p, visemes_of(p), t, t + d, len(words), weight)
                t += d
            words.append((word, w_start, t, known))
            tail = text[s["start"] + b:s["start"] + b + 2]
            if tail[:1] in (",", ";", ":"):
                t += COMMA_PAUSE_S * rate
        spans.append((s_start, t))
        t += SENTENCE_PAUSE_S
    return words, phones, visemes, spans


def _espeak_speech(text: str, sentences, wpm: float):
    """The same from espeak-ng's phonemes and their times (its own pauses included)."""
    from vcm_face import espeak

    timed, word_marks = espeak.timings(text, wpm)
    words = []
    for k, (a, b, start) in enumerate(word_marks):
        end = word_marks[k + 1][2] if k + 1 < len(word_marks) else (timed[-1].end if timed else start)
        words.append((text[a:b], LEAD_IN_S + start, LEAD_IN_S + end, True))
    phones, visemes = [], []
    for p in timed:
        word = max((k for k, (a, _, _) in enumerate(word_marks) if a <= p.char), default=0)
        # espeak's events carry no stress marks: vowels get the weight between a stressed
        # and an unstressed one of the dictionary path, consonants their full shape.
        vowel = any(c in p.phoneme for c in "@3IUiuaeoOAEV0")
        _add_phone(phones, visemes, p.phoneme, espeak.visemes_of(p.phoneme), LEAD_IN_S + p.start, LEAD_IN_S + p.end,
                   word, 0.85 if vowel else 1.0)
    spans = []
    for s in sentences:
        inside = [(LEAD_IN_S + p.start, LEAD_IN_S + p.end) for p in timed if s["start"] <= p.char < s["end"]]
        if inside:
            spans.append((inside[0][0], inside[-1][1]))
        else:
            spans.append(spans[-1] if spans else (LEAD_IN_S, LEAD_IN_S))
    return words, phones, visemes, spans


def _add_phone(phones, visemes, phoneme, vis, start, end, word, weight) -> None:
    phones.append(Phone(phoneme, start, end, word))
    part = (end - start) / len(vis)
    for k, v in enumerate(vis):
        visemes.append(VisemeKey(v, start + k * part, start + (k + 1) * part, weight, phoneme))


def _sentences(text: str, analysis: dict[str, Any]) -> list[dict[str, Any]]:
    out = []
    for s in analysis.get("sentences") or []:
        emotion = s.get("emotion")
        if emotion not in EMOTIONS:
            emotion = None
        mood = s.get("mood") or analysis.get("mood") or {}
        out.append({"start": int(s.get("start", 0)), "end": int(s.get("end", len(text))), "emotion": emotion,
                    "intensity": int(s.get("intensity") or 0) if emotion else 0,
                    "mood": mood.get("emotion") if mood.get("emotion") in EMOTIONS else None,
                    "mood_intensity": float(mood.get("intensity") or 0.0)})
    if not out:
        out.append({"start": 0, "end": len(text), "emotion": None, "intensity": 0, "mood": None,
                    "mood_intensity": 0.0})
    return out


def _expression_keys(sentences, spans, duration) -> dict[str, Keys]:
    """Each sentence's emotion ramps in with its intensity, then settles toward the mood."""
    level = {e: 0.0 for e in EMOTIONS}
    keys = {e: Keys([0.0], [0.0]) for e in EMOTIONS}
    for s, (start, end) in zip(sentences, spans):
        onset = max(0.0, start - 0.15)
        if s["emotion"]:
            target = {e: 0.0 for e in EMOTIONS}
            target[s["emotion"]] = LEVEL_OF_INTENSITY[min(3, s["intensity"])]
        else:  # a sentence without emotion keeps the face the mood has left
            target = dict(level)
        for e in EMOTIONS:
            if target[e] == level[e] == 0.0:
                continue
            keys[e].add(onset, level[e])
            keys[e].add(onset + RAMP_IN_S, target[e])
            keys[e].add(end, target[e])
        # Between sentences and after the last, the face falls back toward the mood.
        settle = {e: 0.0 for e in EMOTIONS}
        if s["mood"]:
            settle[s["mood"]] = min(10.0, s["mood_intensity"] / 3.0 * 10.0 * 0.6)
        for e in EMOTIONS:
            if settle[e] == target[e] == 0.0 and level[e] == 0.0:
                continue
            keys[e].add(end + SETTLE_S, settle[e])
        level = settle
    for e in EMOTIONS:
        keys[e].add(max(duration, keys[e].times[-1] + 1e-3), level[e])
    return keys


def level_at(keys: Keys, t: float) -> float:
    return float(np.interp(t, keys.times, keys.values))


def blink_state(expressions: dict[str, Keys], t: float) -> str:
    """``extreme``, ``anger`` or ``normal``: which blink rate applies at time ``t``."""
    levels = {e: level_at(k, t) for e, k in expressions.items()}
    top = max(levels, key=levels.get)
    if levels[top] >= EXTREME_LEVEL:
        return "extreme"
    if top == "anger" and levels[top] > 0.5:
        return "anger"
    return "normal"


def _blinks(rng: random.Random, expressions, duration) -> list[tuple[float, float]]:
    out = []
    t = rng.uniform(0.3, 1.5)
    while t < duration:
        length = rng.triangular(0.1, 0.4, 0.17)
        out.append((t, length))
        end = t + length
        if rng.random() < 0.12 and end + 0.08 + 0.12 < duration:  # a double blink
            second = rng.triangular(0.1, 0.25, 0.14)
            out.append((end + 0.08, second))
            end += 0.08 + second
        mean = BLINK_MEAN_S[blink_state(expressions, end)]
        t = end + mean * rng.uniform(0.7, 1.3) - length
    return out


def _head_motion(rng, speech, sentences, spans) -> list[tuple[float, float, float, float]]:
    """Small random yaw, pitch and roll while speaking, at rest before and after."""
    start, end = speech
    keys = [(start, 0.0, 0.0, 0.0)]
    t = start + rng.uniform(0.25, 0.45)
    while t < end - 0.2:
        energy = 1.0
        for s, (a, b) in zip(sentences, spans):
            if a <= t <= b:
                energy = 1.0 + 0.25 * s["intensity"]
        amp = math.radians(2.5) * energy
        keys.append((t, rng.uniform(-amp, amp), rng.uniform(-0.7 * amp, 0.7 * amp), rng.uniform(-0.4 * amp, 0.4 * amp)))
        t += rng.uniform(0.35, 0.75)
    keys.append((end, 0.0, 0.0, 0.0))
    return keys


def _breaths(sentences, spans) -> list[tuple[float, str, float]]:
    out = []
    for s, (_, end) in zip(sentences, spans):
        if "gasp_at" in s:
            out.append((s["gasp_at"], "gasp", 1.0))
        out.append((end + 0.05, "breath", 0.5 + 0.15 * s["intensity"]))
    return sorted(out)


def _gaze(rng, speech, duration, listener) -> list[tuple[float, tuple[float, float, float]]]:
    """On the listener, with saccades aside while speaking; back on the listener at the end."""
    lx, ly, lz = listener
    keys = [(0.0, listener)]
    t = speech[0] + rng.uniform(0.3, 0.9)
    while t < speech[1] - 0.3:
        away = rng.random() < 0.45
        dx = rng.uniform(0.08, 0.2) * rng.choice((-1, 1)) if away else rng.uniform(-0.02, 0.02)
        dz = rng.uniform(-0.08, 0.05) if away else rng.uniform(-0.015, 0.015)
        hold = rng.uniform(0.25, 0.7)
        # A saccade takes 20-80 ms: hold, jump, hold, jump back.
        keys += [(t - 0.04, listener), (t, (lx + dx, ly, lz + dz)), (t + hold, (lx + dx, ly, lz + dz)),
                 (t + hold + 0.05, listener)]
        t += hold + rng.uniform(0.5, 1.2)
    end = max(speech[1], keys[-1][0] + 0.05)
    keys.append((end, listener))
    keys.append((max(duration, end + 0.1), listener))
    return keys
