"""What a message does to its sender's face: the Emotion Analyser's reading (with the
sender's own mood history) and the keyframer's performance, as JSON the clients play.

The clients sample the keyframes themselves (``web/chat.js``), with the rig's
expression table that the welcome frame carries: a message travels as a few hundred
numbers rather than as sampled frames of 68 morph targets.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from vcm_face.arkit import ARKIT_NAMES
from vcm_face.controls import EMOTIONS, EXPRESSION_GAMMA, EXPRESSION_MATRIX
from vcm_face.keyframer import Performance, keyframe
from vcm_face.sampling import ARTICULATION, BREATH_PERIOD_S, COARTICULATION_S


def _r(x: float) -> float:
    return round(float(x), 3)


def rig_table() -> dict[str, Any]:
    """What a client needs to turn keyframes into morph weights: per expression, the ARKit
    weights at level 10 (the sum of its action units), the level curve's gamma, and the
    viseme blending the face plugin's sampler uses."""
    expressions = {}
    for i, emotion in enumerate(EMOTIONS):
        row = EXPRESSION_MATRIX[i]
        expressions[emotion] = {ARKIT_NAMES[j]: _r(row[j]) for j in range(len(ARKIT_NAMES)) if abs(row[j]) > 1e-4}
    return {"gamma": EXPRESSION_GAMMA, "expressions": expressions, "coarticulation_s": COARTICULATION_S,
            "articulation": ARTICULATION, "breath_period_s": BREATH_PERIOD_S}


def keyframes_json(perf: Performance) -> dict[str, Any]:
    """A performance as the ``keyframes`` of a message frame (times in seconds from its start)."""
    expressions = {}
    for emotion, keys in perf.expressions.items():
        if any(v > 0 for v in keys.values):
            expressions[emotion] = [[_r(t), _r(v)] for t, v in zip(keys.times, keys.values)]
    return {
        "duration": _r(perf.duration),
        "speech": [_r(perf.speech[0]), _r(perf.speech[1])],
        "words": [[w, _r(a), _r(b)] for w, a, b, _ in perf.words],
        "visemes": [[k.viseme, _r(k.start), _r(k.end), _r(k.weight)] for k in perf.visemes if k.viseme != "sil"],
        "expressions": expressions,
        "blinks": [[_r(s), _r(d)] for s, d in perf.blinks],
        "head": [[_r(t), _r(y), _r(p), _r(r)] for t, y, p, r in perf.head],
        "breaths": [[_r(t), kind, _r(s)] for t, kind, s in perf.breaths],
    }


def analysis_json(analysis: dict[str, Any]) -> dict[str, Any]:
    """The analyser's reading as clients get it: the message's emotion and intensity, the
    speaker's mood, and per sentence its emotion and the rules that fired."""
    mood = analysis.get("mood") or {}
    sentences = []
    for s in analysis.get("sentences", []):
        rules = list(s.get("rules", []))
        for w in s.get("words", []):
            rules += [f"{w['word']}:{r}" for r in w.get("rules", [])]
        sentences.append({"text": s.get("text"), "emotion": s.get("emotion"), "intensity": s.get("intensity", 0),
                          "scores": _found(s.get("scores")), "words": [w["word"] for w in s.get("words", [])],
                          "rules": rules})
    return {"emotion": analysis.get("emotion"), "intensity": analysis.get("intensity", 0),
            "scores": _found(analysis.get("scores")),
            "mood": {"emotion": mood.get("emotion"), "intensity": _r(mood.get("intensity") or 0.0)},
            "rules": sorted({r for s in sentences for r in s["rules"]}), "sentences": sentences}


def _found(scores: dict[str, float] | None) -> dict[str, float]:
    """The graded intensities (0-1) of the emotions found; the others are 0 and left out."""
    return {k: v for k, v in (scores or {}).items() if v > 0}


@dataclass
class Voices:
    """The analyser and keyframer for every speaker of a server: each speaker's mood is
    their own (the analyser keeps it by speaker), so a sad user does not sadden the room."""

    analyser: Any = None
    wpm: float = 165.0

    def __post_init__(self) -> None:
        if self.analyser is None:
            from vcm_emotion.component import RulesAnalyser

            self.analyser = RulesAnalyser.configured({"perspective": "speaker"})

    def speak(self, speaker: str, text: str, seed: int | None) -> tuple[dict[str, Any], dict[str, Any]]:
        """(analysis, keyframes) for ``text`` said by ``speaker`` (a room-qualified name)."""
        analysis = self.analyser.analyse(text, speaker)
        if seed is None:
            seed = int.from_bytes(hashlib.sha256(speaker.encode()).digest()[:4], "big")
        try:
            perf = keyframe(text, analysis, wpm=self.wpm, seed=seed)
            frames = keyframes_json(perf)
        except ValueError:  # nothing pronounceable (":-)", "!!!"): the face shows the emotion, silently
            frames = silent_keyframes(analysis)
        return analysis_json(analysis), frames


def silent_keyframes(analysis: dict[str, Any]) -> dict[str, Any]:
    """Keyframes for a message with no words to say: the expression rises and settles."""
    emotion, level = analysis.get("emotion"), float(analysis.get("intensity") or 0)
    peak = min(10.0, 10.0 * level / 3.0)
    expressions = {emotion: [[0.0, 0.0], [0.3, _r(peak)], [1.5, _r(peak * 0.6)], [2.5, _r(peak * 0.4)]]} \
        if emotion and peak > 0 else {}
    return {"duration": 2.5, "speech": [0.0, 0.0], "words": [], "visemes": [], "expressions": expressions,
            "blinks": [[1.2, 0.15]], "head": [[0.0, 0.0, 0.0, 0.0]], "breaths": []}


def weights_at(keys: dict[str, Any], rig: dict[str, Any], t: float) -> dict[str, float]:
    """Morph weights at ``t`` s into a message, as ``web/chat.js`` computes them (the tests
    compare the page's weights with these)."""
    out: dict[str, float] = {}
    gamma = rig["gamma"]
    for emotion, points in keys["expressions"].items():
        level = _interp(t, points)
        share = (min(max(level, 0.0), 10.0) / 10.0) ** gamma
        for name, w in rig["expressions"][emotion].items():
            out[name] = out.get(name, 0.0) + share * w
    co = rig["coarticulation_s"]
    for viseme, start, end, weight in keys["visemes"]:
        edge = min(co, (end - start) / 2)
        env = weight * rig["articulation"] * _interp(t, [[start - co, 0.0], [start + edge, 1.0], [end - edge, 1.0],
                                                         [end + co, 0.0]])
        name = f"viseme_{viseme}"
        out[name] = max(out.get(name, 0.0), env)
    return {k: min(1.0, max(0.0, v)) for k, v in out.items() if not math.isclose(v, 0.0, abs_tol=1e-6)}


def _interp(t: float, points: list[list[float]]) -> float:
    """The piecewise-linear value at ``t`` of (time, value) points, held flat beyond them."""
    return float(np.interp(t, [p[0] for p in points], [p[1] for p in points]))
