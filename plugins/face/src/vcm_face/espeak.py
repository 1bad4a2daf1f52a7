"""Phoneme timings from espeak-ng, when it is installed and asked for.

espeak-ng reports, while it synthesises, a phoneme event with its start in
milliseconds and a word event with the word's character span; the audio itself is
discarded. The library (Debian ``libespeak-ng1``, pulled in by ``espeak-ng``) is
loaded with ctypes, so there is no Python dependency. Its phonemes are espeak's
English mnemonics, mapped here to the same visemes as the ARPAbet ones.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import threading
from dataclasses import dataclass
from functools import lru_cache

_EVENT_WORD, _EVENT_PHONEME = 1, 7
_OUTPUT_SYNCHRONOUS = 2
_INIT_PHONEME_EVENTS, _INIT_DONT_EXIT = 0x0001, 0x8000
_POS_CHARACTER, _CHARS_UTF8 = 1, 1
_RATE = 1
_LOCK = threading.Lock()  # espeak-ng keeps global state

#: espeak-ng English phoneme mnemonics (stress marks removed) -> visemes
ESPEAK_VISEMES: dict[str, tuple[str, ...]] = {
    "@": ("aa",), "@2": ("aa",), "@5": ("aa",), "3": ("aa",), "a#": ("aa",), "V": ("aa",), "a": ("aa",),
    "aa": ("aa",), "A:": ("aa",), "A@": ("aa", "RR"), "3:": ("RR",), "@L": ("nn",),
    "aI": ("aa", "I"), "aU": ("aa", "U"), "eI": ("E", "I"), "oU": ("O", "U"), "OI": ("O", "I"),
    "e": ("E",), "E": ("E",), "e@": ("E",), "i": ("I",), "i:": ("I",), "I": ("I",), "I#": ("I",),
    "I2": ("I",), "i@": ("I",), "0": ("O",), "O": ("O",), "O:": ("O",), "O@": ("O",), "o@": ("O",),
    "u:": ("U",), "U": ("U",), "U@": ("U",), "u": ("U",),
    "p": ("PP",), "b": ("PP",), "m": ("PP",), "f": ("FF",), "v": ("FF",), "T": ("TH",), "D": ("TH",),
    "t": ("DD",), "d": ("DD",), "t#": ("DD",), "k": ("kk",), "g": ("kk",), "N": ("kk",), "x": ("kk",),
    "h": ("kk",), "tS": ("CH",), "dZ": ("CH",), "S": ("CH",), "Z": ("CH",), "s": ("SS",), "z": ("SS",),
    "n": ("nn",), "l": ("nn",), "r": ("RR",), "r-": ("RR",), "w": ("WW",), "j": ("I",), "?": ("sil",),
}


class _Id(ctypes.Union):
    _fields_ = [("number", ctypes.c_int), ("name", ctypes.c_char_p), ("string", ctypes.c_char * 8)]


class _Event(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("unique_identifier", ctypes.c_uint), ("text_position", ctypes.c_int),
                ("length", ctypes.c_int), ("audio_position", ctypes.c_int), ("sample", ctypes.c_int),
                ("user_data", ctypes.c_void_p), ("id", _Id)]


_CALLBACK = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(ctypes.c_short), ctypes.c_int, ctypes.POINTER(_Event))


@dataclass(frozen=True)
class Timed:
    """A phoneme (espeak mnemonic) from ``start`` to ``end`` seconds, spoken for the
    character at ``char`` (0-based) of the text."""

    phoneme: str
    start: float
    end: float
    char: int


@lru_cache(maxsize=1)
def _library():
    name = ctypes.util.find_library("espeak-ng") or "libespeak-ng.so.1"
    try:
        lib = ctypes.CDLL(name)
    except OSError:
        return None
    if lib.espeak_Initialize(_OUTPUT_SYNCHRONOUS, 0, None, _INIT_PHONEME_EVENTS | _INIT_DONT_EXIT) <= 0:
        return None
    return lib


def available() -> bool:
    """Whether the espeak-ng library can be loaded here."""
    return _library() is not None


def visemes_of(phoneme: str) -> tuple[str, ...]:
    """Visemes for an espeak mnemonic; unknown ones fall back on their first letter, then silence."""
    core = phoneme.strip("'%=,")
    return ESPEAK_VISEMES.get(core) or ESPEAK_VISEMES.get(core[:1]) or ("sil",)


def timings(text: str, wpm: float = 165.0, voice: str = "en") -> tuple[list[Timed], list[tuple[int, int, float]]]:
    """Phonemes with their times, and words as ``(start char, end char, start s)``, as espeak-ng says them."""
    lib = _library()
    if lib is None:
        raise LookupError("espeak-ng is not installed (Debian: apt install espeak-ng)")
    events: list[tuple[int, int, int, int, str]] = []

    def collect(_wav, _n, ev) -> int:
        i = 0
        while ev[i].type != 0:
            e = ev[i]
            if e.type == _EVENT_PHONEME:
                events.append((e.audio_position, _EVENT_PHONEME, e.text_position, 0,
                               bytes(e.id.string).split(b"\0")[0].decode("utf-8", "replace")))
            elif e.type == _EVENT_WORD:
                events.append((e.audio_position, _EVENT_WORD, e.text_position, e.length, ""))
            i += 1
        return 0

    data = text.encode("utf-8")
    # espeak counts characters from 1; Python strings index code points, as does espeak for UTF-8 input.
    with _LOCK:
        keep = _CALLBACK(collect)
        lib.espeak_SetSynthCallback(keep)
        if lib.espeak_SetVoiceByName(voice.encode()) != 0:
            raise LookupError(f"espeak-ng has no voice {voice!r}")
        lib.espeak_SetParameter(_RATE, int(round(max(80.0, min(450.0, wpm)))), 0)
        lib.espeak_Synth(data, len(data) + 1, 0, _POS_CHARACTER, 0, _CHARS_UTF8, None, None)
        lib.espeak_Synchronize()
    phones: list[Timed] = []
    words: list[tuple[int, int, float]] = []
    marks = [e for e in events if e[1] == _EVENT_PHONEME]
    for k, (ms, _, pos, _, name) in enumerate(marks):
        end = marks[k + 1][0] if k + 1 < len(marks) else ms + 80
        if name.startswith("_") or end <= ms:  # a pause, or a phoneme espeak merged into the next
            continue
        phones.append(Timed(name, ms / 1000.0, end / 1000.0, max(0, pos - 1)))
    for ms, kind, pos, length, _ in events:
        if kind == _EVENT_WORD:
            words.append((max(0, pos - 1), max(0, pos - 1) + length, ms / 1000.0))
    return phones, words
