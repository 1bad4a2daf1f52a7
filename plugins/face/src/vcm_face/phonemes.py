"""Words to ARPAbet phonemes: the CMU Pronouncing Dictionary, then letter-to-sound rules.

The dictionary's data file is read directly (BSD-style licence); the PyPI package's
GPL wrapper is not imported. Words it lacks (names, slang, typos) go through a
compact set of English letter-to-sound rules: longest grapheme match first, with
the few context rules that matter most (soft c and g, magic e, final y).
"""

from __future__ import annotations

import re
from functools import lru_cache

from vcm_face.assets import ensure_assets

VOWELS = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY", "UH", "UW"}
_WORD = re.compile(r"[A-Za-z]+(?:'[A-Za-z]+)?|\d+")


@lru_cache(maxsize=1)
def _dictionary(path: str) -> dict[str, tuple[str, ...]]:
    entries: dict[str, tuple[str, ...]] = {}
    with open(path, encoding="latin-1") as fh:
        for line in fh:
            word, _, rest = line.partition(" ")
            if "(" in word:  # alternative pronunciations: keep the first
                continue
            entries[word] = tuple(rest.split("#", 1)[0].split())
    return entries


def dictionary() -> dict[str, tuple[str, ...]]:
    return _dictionary(str(ensure_assets() / "cmudict" / "cmudict.dict"))


# Grapheme -> phonemes, longest first. Vowel values are the commonest "short" ones;
# the context rules in _rule_phonemes adjust them.
_GRAPHEMES: dict[str, tuple[str, ...]] = {
    "tion": ("SH", "AH", "N"), "sion": ("ZH", "AH", "N"), "ough": ("AO",), "augh": ("AO",), "eigh": ("EY",),
    "igh": ("AY",), "tch": ("CH",), "dge": ("JH",), "sch": ("S", "K"), "que": ("K",),
    "ch": ("CH",), "sh": ("SH",), "th": ("TH",), "ph": ("F",), "wh": ("W",), "ck": ("K",), "ng": ("NG",),
    "qu": ("K", "W"), "kn": ("N",), "wr": ("R",), "gh": (), "ee": ("IY",), "ea": ("IY",), "oo": ("UW",),
    "ou": ("AW",), "ow": ("OW",), "oi": ("OY",), "oy": ("OY",), "ai": ("EY",), "ay": ("EY",), "au": ("AO",),
    "aw": ("AO",), "ew": ("UW",), "ie": ("IY",), "ei": ("EY",), "oa": ("OW",), "ue": ("UW",), "er": ("ER",),
    "ir": ("ER",), "ur": ("ER",), "ar": ("AA", "R"), "or": ("AO", "R"), "ll": ("L",), "ss": ("S",),
    "tt": ("T",), "pp": ("P",), "bb": ("B",), "dd": ("D",), "ff": ("F",), "mm": ("M",), "nn": ("N",),
    "rr": ("R",), "zz": ("Z",), "gg": ("G",), "cc": ("K",), "x": ("K", "S"),
    "a": ("AE",), "b": ("B",), "c": ("K",), "d": ("D",), "e": ("EH",), "f": ("F",), "g": ("G",), "h": ("HH",),
    "i": ("IH",), "j": ("JH",), "k": ("K",), "l": ("L",), "m": ("M",), "n": ("N",), "o": ("AA",), "p": ("P",),
    "q": ("K",), "r": ("R",), "s": ("S",), "t": ("T",), "u": ("AH",), "v": ("V",), "w": ("W",), "y": ("Y",),
    "z": ("Z",),
}
_LONG = {"a": "EY", "e": "IY", "i": "AY", "o": "OW", "u": "UW"}
_DIGITS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


def letter_to_sound(word: str) -> tuple[str, ...]:
    """Phonemes for a word the dictionary lacks, by English spelling rules."""
    w = word.lower().replace("'", "")
    out: list[str] = []
    i = 0
    n = len(w)
    while i < n:
        # magic e: vowel + one consonant + final e ("bike", "hope") is long, e silent
        if w[i] in _LONG and i + 2 == n - 1 and w[-1] == "e" and w[i + 1] not in "aeiouwy" and i > 0:
            out.append(_LONG[w[i]])
            out.extend(_GRAPHEMES.get(w[i + 1], ()))
            break
        if w[i] == "e" and i == n - 1 and i > 1:  # other final e: silent
            break
        if w[i] == "y" and i == n - 1 and i > 0:  # final y: "happy", "sky"
            out.append("IY" if n > 3 else "AY")
            break
        if w[i] == "c" and i + 1 < n and w[i + 1] in "eiy":  # soft c
            out.append("S")
            i += 1
            continue
        if w[i] == "g" and i + 1 < n and w[i + 1] in "eiy" and i > 0:  # soft g (not word-initial "get")
            out.append("JH")
            i += 1
            continue
        for size in (4, 3, 2, 1):
            piece = w[i:i + size]
            if piece in _GRAPHEMES:
                out.extend(_GRAPHEMES[piece])
                i += size
                break
        else:
            i += 1  # a letter outside a-z: nothing to say
    # collapse doubled phonemes the graphemes produce across boundaries ("bookkeeper")
    return tuple(p for k, p in enumerate(out) if k == 0 or p != out[k - 1] or p in VOWELS)


def words_of(text: str) -> list[tuple[str, int, int]]:
    """``(word, start, end)`` spans of the pronounceable words in ``text``."""
    return [(m.group(), m.start(), m.end()) for m in _WORD.finditer(text)]


def phonemes(word: str) -> tuple[tuple[str, ...], bool]:
    """A word's phonemes with stress digits, and whether the dictionary knew it."""
    if word.isdigit():
        out: list[str] = []
        for d in word[:12]:
            out.extend(phonemes(_DIGITS[int(d)])[0])
        return tuple(out), True
    found = dictionary().get(word.lower())
    if found is not None:
        return found, True
    return tuple(p + ("1" if p in VOWELS else "") for p in letter_to_sound(word)), False
