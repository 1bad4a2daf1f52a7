"""ARPAbet phonemes to visemes, with durations at a natural speaking rate.

Durations are base values per phoneme class (stressed vowels longest), in line with
the segment durations of read American English (Klatt's 1979 duration model gives
vowels 60-230 ms and consonants 40-130 ms); they are then scaled to the requested
speaking rate in words per minute, 165 by default, a typical conversational rate.
"""

from __future__ import annotations

#: ARPAbet (stress removed) -> viseme; diphthongs move between two visemes
PHONEME_VISEMES: dict[str, tuple[str, ...]] = {
    "AA": ("aa",), "AE": ("aa",), "AH": ("aa",), "AO": ("O",), "AW": ("aa", "U"), "AY": ("aa", "I"),
    "EH": ("E",), "ER": ("RR",), "EY": ("E", "I"), "IH": ("I",), "IY": ("I",), "OW": ("O", "U"),
    "OY": ("O", "I"), "UH": ("U",), "UW": ("U",),
    "B": ("PP",), "M": ("PP",), "P": ("PP",), "F": ("FF",), "V": ("FF",), "TH": ("TH",), "DH": ("TH",),
    "D": ("DD",), "T": ("DD",), "K": ("kk",), "G": ("kk",), "NG": ("kk",), "HH": ("kk",),
    "CH": ("CH",), "JH": ("CH",), "SH": ("CH",), "ZH": ("CH",), "S": ("SS",), "Z": ("SS",),
    "N": ("nn",), "L": ("nn",), "R": ("RR",), "W": ("WW",), "Y": ("I",),
}

_STOPS = {"B", "P", "D", "T", "K", "G"}
_FRICATIVES = {"F", "V", "TH", "DH", "S", "Z", "SH", "ZH", "HH", "CH", "JH"}
_DIPHTHONGS = {"AW", "AY", "EY", "OW", "OY"}


def base_duration(phoneme: str) -> float:
    """Seconds for one phoneme (with its stress digit, if a vowel) at the reference rate."""
    core = phoneme.rstrip("012")
    stress = phoneme[-1] if phoneme[-1].isdigit() else ""
    if core in _DIPHTHONGS:
        return 0.17 if stress == "1" else 0.12
    if stress:  # a vowel
        return {"1": 0.13, "2": 0.10}.get(stress, 0.065)
    if core in _STOPS:
        return 0.065
    if core in _FRICATIVES:
        return 0.09
    return 0.06  # nasals, liquids, glides


#: words per minute the base durations give for typical English (about 3.4 phonemes a word)
REFERENCE_WPM = 170.0


def visemes_of(phoneme: str) -> tuple[str, ...]:
    return PHONEME_VISEMES[phoneme.rstrip("012")]
