"""The emotion lexicon: words, phrases, emoticons and acronyms, with custom layers.

The base lexicon ships as ``data/lexicon.tsv`` (built by
``scripts/build_lexicon.py``); phrases and emoticons are the team's own lists.
A domain dictionary (YAML or CSV) layers entries on top: its words replace the
base's, and ``none`` removes a word.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from functools import lru_cache
from pathlib import Path
from typing import Final, final

from vcm_core.errors import InputError
from vcm_core.filenames import TooLarge, read_text_at_most
from vcm_emotion.text import words as words_of

CATEGORIES: Final = ("happy", "sad", "anger", "fear", "disgust", "surprise")
POLARITY: Final = {"happy": 1, "surprise": 1, "sad": -1, "anger": -1, "fear": -1, "disgust": -1}
_PREFIX_NEGATING: Final = ("un", "dis", "non", "in", "im")
# (suffix, replacement, the parts of speech of bases it attaches to): "kinds" is not
# "kind" (adjective) made plural, nor "likely" "like" (verb) made an adverb.
_SUFFIXES: Final = (("ily", "y", "a"), ("ly", "", "a"), ("ness", "", "a"), ("iness", "y", "a"), ("est", "", "a"),
                    ("iest", "y", "a"), ("er", "", "av"), ("ful", "", "n"), ("fully", "", "n"), ("ing", "", "vn"),
                    ("ing", "e", "vn"), ("ed", "", "vn"), ("ed", "e", "vn"), ("s", "", "nv"), ("es", "", "nv"),
                    ("ies", "y", "nv"))
#: The suffixes by their last letter, in the order above: a word is tried only against
#: those it can end with (first sight of a word is most of a fresh analyser's cost).
_SUFFIXES_BY_LAST: dict[str, tuple[tuple[str, str, str], ...]] = {}
for _rule in _SUFFIXES:
    _SUFFIXES_BY_LAST[_rule[0][-1]] = (*_SUFFIXES_BY_LAST.get(_rule[0][-1], ()), _rule)


@final
class Entry:
    """One lexicon entry: a word (or phrase, emoticon, acronym), its category and intensity
    (1-3), whether its usage is mixed, its part of speech and where it came from.

    Entries are not changed once made. A plain class rather than a dataclass, so that
    mypyc compiles its constructor too: the base lexicon makes 25,000 at start-up.
    """

    def __init__(self, word: str, category: str, intensity: int, ambiguous: bool = False, pos: str = "",
                 source: str = "") -> None:
        self.word = word
        self.category = category
        self.intensity = intensity
        self.ambiguous = ambiguous
        self.pos = pos
        self.source = source

    def _fields(self) -> tuple[str, str, int, bool, str, str]:
        return self.word, self.category, self.intensity, self.ambiguous, self.pos, self.source

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Entry) and self._fields() == other._fields()

    def __hash__(self) -> int:
        return hash(self._fields())

    def __repr__(self) -> str:
        word, category, intensity, ambiguous, pos, source = self._fields()
        return (f"Entry(word={word!r}, category={category!r}, intensity={intensity!r}, ambiguous={ambiguous!r}, "
                f"pos={pos!r}, source={source!r})")

    @property
    def depth(self) -> int:
        """How many WordNet steps from a seed (0 for seeds, their synonyms and the team's lists)."""
        _, _, depth = self.source.partition(":")
        return int(depth) if depth.isdigit() else 0


#: The shipped tables, beside this module (read as files: importlib.resources would
#: add its own imports to every start-up).
DATA: Final = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


def _lines(name: str) -> list[str]:
    with open(os.path.join(DATA, name), encoding="utf-8") as fh:
        text = fh.read()
    return [line for line in text.splitlines() if line and not line.startswith("#")]


def _rows(name: str) -> list[list[str]]:
    return [line.split("\t") for line in _lines(name)]


def _word_entry(line: str) -> Entry:
    """The entry of one ``lexicon.tsv`` line: word, pos, category, intensity, ambiguous, source."""
    word, pos, category, intensity, ambiguous, source = line.split("\t")
    return Entry(word, category, int(intensity), ambiguous == "1", pos, source)


class Words:
    """The lexicon's words: entries by word, each made from its ``lexicon.tsv`` line when
    first asked for, so that start-up splits no line that an analysis never looks up
    (most of the 25,000). Entries given as entries take precedence over lines."""

    def __init__(self, lines: dict[str, str], entries: dict[str, Entry]) -> None:
        self._lines = lines
        self._entries = entries

    def get(self, word: str) -> Entry | None:
        entry = self._entries.get(word)
        if entry is None:
            line = self._lines.get(word)
            if line is None:
                return None
            entry = self._entries[word] = _word_entry(line)
        return entry

    def __getitem__(self, word: str) -> Entry:
        entry = self.get(word)
        if entry is None:
            raise KeyError(word)
        return entry

    def __contains__(self, word: object) -> bool:
        return word in self._entries or word in self._lines

    def keys(self) -> list[str]:
        return [*self._lines, *(w for w in self._entries if w not in self._lines)]

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys())

    def __len__(self) -> int:
        return len(self._lines) + sum(1 for w in self._entries if w not in self._lines)

    def values(self) -> list[Entry]:
        return [self[w] for w in self.keys()]

    def items(self) -> list[tuple[str, Entry]]:
        return [(w, self[w]) for w in self.keys()]


class Lexicon:
    """Word, phrase and emoticon look-ups, with affix handling for unknown words."""

    def __init__(self, words: Words | dict[str, Entry], phrases: dict[tuple[str, ...], Entry],
                 emoticons: dict[str, Entry], acronyms: dict[str, Entry]) -> None:
        self.words = words if isinstance(words, Words) else Words({}, dict(words))
        self.phrases, self.emoticons, self.acronyms = phrases, emoticons, acronyms
        # First word -> the lengths of the phrases it starts, longest first, and the second
        # words of those phrases: "i" starts phrases, "i need" none, and one set look-up
        # says so before any slice is made.
        starts: dict[str, set[int]] = {}
        seconds: dict[str, set[str]] = {}
        for key in phrases:
            starts.setdefault(key[0], set()).add(len(key))
            seconds.setdefault(key[0], set()).add(key[1])
        self.phrase_starts = {w: tuple(sorted(sizes, reverse=True)) for w, sizes in starts.items()}
        self.phrase_start_set = frozenset(self.phrase_starts)
        self.phrase_seconds = {w: frozenset(second) for w, second in seconds.items()}
        self.emoticon_set = frozenset(emoticons)
        self.acronym_set = frozenset(acronyms)
        self._affix: dict[str, Entry | None] = {}

    def __len__(self) -> int:
        return len(self.words) + len(self.phrases) + len(self.emoticons) + len(self.acronyms)

    @classmethod
    def base(cls) -> Lexicon:
        return _base()

    def lookup(self, word: str) -> tuple[Entry | None, str | None]:
        """The entry for ``word`` and, when affixes were needed, how it was found."""
        entry = self.words.get(word)
        if entry is not None:
            return entry, None
        if word in self._affix:
            found = self._affix[word]
            return found, ("affix" if found else None)
        found = None
        if len(word) > 4:
            for suffix, repl, pos in _SUFFIXES_BY_LAST.get(word[-1], ()):
                if word.endswith(suffix) and len(word) - len(suffix) >= 3:
                    base = self.words.get(word[: -len(suffix)] + repl)
                    if base is not None and (not base.pos or base.pos in pos):
                        bump = 1 if suffix in ("est", "iest") else 0
                        found = Entry(word, base.category, min(3, base.intensity + bump), True, base.pos, "suffix")
                        break
            if found is None:
                for prefix in _PREFIX_NEGATING:
                    if word.startswith(prefix) and word[len(prefix):] in self.words:
                        # "unhappy" absent from the lexicon: the prefix negates, and a negated
                        # emotion carries none (it does not imply the opposite).
                        found = Entry(word, "", 0, True, "", "negating-prefix")
                        break
        if len(self._affix) < 100_000:
            self._affix[word] = found
        return found, ("affix" if found else None)

    def layered(self, path: Path) -> Lexicon:
        """A copy with a domain dictionary (YAML mapping or CSV rows) on top."""
        words, phrases = dict(self.words.items()), dict(self.phrases)
        for word, category, intensity in read_domain(path):
            key = tuple(words_of(word))
            if category is None:
                words.pop(word, None)
                phrases.pop(key, None)
                continue
            entry = Entry(word, category, intensity, False, "", f"domain:{path.name}")
            if len(key) > 1:
                phrases[key] = entry
            else:
                words[word] = entry
        return Lexicon(words, phrases, self.emoticons, self.acronyms)


#: The most of a domain dictionary read: a device such as /dev/zero never ends.
MAX_DICTIONARY_BYTES: Final = 64 << 20


def read_domain(path: Path) -> list[tuple[str, str | None, int]]:
    """(word, category or None, intensity) rows of a domain dictionary, checked."""
    if not path.exists():
        raise InputError(f"{path}: dictionary not found")
    suffix = path.suffix.lower()
    if suffix not in (".yaml", ".yml", ".csv"):
        raise InputError(f"{path}: dictionaries are .yaml or .csv")
    try:
        text = read_text_at_most(path, MAX_DICTIONARY_BYTES)
    except TooLarge:
        raise InputError(f"{path}: more than {MAX_DICTIONARY_BYTES >> 20} MiB, not a dictionary") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror}") from None
    return _yaml_rows(path, text) if suffix != ".csv" else _csv_rows(path, text)


def _yaml_rows(path: Path, text: str) -> list[tuple[str, str | None, int]]:
    import yaml

    try:
        doc = yaml.safe_load(text) or {}
    except yaml.YAMLError as exc:
        raise InputError(f"{path}: not valid YAML: {exc}") from None
    entries = doc.get("words", doc) if isinstance(doc, dict) else None
    if not isinstance(entries, dict):
        raise InputError(f"{path}: expected a mapping of word: {{category, intensity}}")
    rows: list[tuple[str, str | None, int]] = []
    for word, spec in entries.items():
        if spec in (None, "none"):
            rows.append((str(word).lower(), None, 0))
            continue
        if isinstance(spec, str):
            spec = {"category": spec}
        if not isinstance(spec, dict):
            raise InputError(f"{path}: {str(word)!r}: expected a category, or {{category, intensity}}, "
                             f"got {spec!r}")
        rows.append(_checked(path, str(word), spec.get("category"), spec.get("intensity", 2)))
    return rows


def _csv_rows(path: Path, text: str) -> list[tuple[str, str | None, int]]:
    import csv
    import io

    rows: list[tuple[str, str | None, int]] = []
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        for row in reader:
            n = reader.line_num  # the line a row ends on (a quoted field may span lines)
            if not row or row[0].startswith("#") or (n == 1 and row[0].lower() == "word"):
                continue
            category = row[1] if len(row) > 1 else None
            if category in (None, "", "none"):
                rows.append((row[0].lower(), None, 0))
                continue
            rows.append(_checked(path, row[0], category, row[2] if len(row) > 2 else 2, line=n))
    except csv.Error as exc:
        raise InputError(f"{path}: not valid CSV: {exc}") from None
    return rows


def _checked(path: Path, word: str, category, intensity, line: int | None = None) -> tuple[str, str, int]:
    where = f"{path}:{line}" if line else f"{path}: {word!r}"
    if category not in CATEGORIES:
        raise InputError(f"{where}: category must be one of {', '.join(CATEGORIES)}, got {category!r}")
    try:
        level = int(intensity)
    except (TypeError, ValueError):
        raise InputError(f"{where}: intensity must be 1, 2 or 3, got {intensity!r}") from None
    if level not in (1, 2, 3):
        raise InputError(f"{where}: intensity must be 1, 2 or 3, got {level}")
    return word.lower().strip(), category, level


@lru_cache(maxsize=1)
def _base() -> Lexicon:
    lines: dict[str, str] = {}
    lemmas: list[str] = []  # WordNet's multi-word lemmas, which are phrases
    for line in _lines("lexicon.tsv"):
        word = line[: line.find("\t")]
        if " " in word:
            lemmas.append(line)
        else:
            lines[word] = line
    words: dict[str, Entry] = {}
    phrases = {}
    for phrase, category, intensity in _rows("phrases.tsv"):
        category = "" if category == "none" else category  # an idiom that hides its words
        key = tuple(words_of(phrase))
        entry = Entry(phrase, category, int(intensity), False, "phrase", "phrase")
        if len(key) == 1:
            words[key[0]] = entry  # "goodbye": a one-word idiom is a word
        else:
            phrases[key] = entry
    for line in lemmas:
        entry = _word_entry(line)
        phrases.setdefault(tuple(entry.word.split()), entry)
    emoticons, acronyms = {}, {}
    for token, category, intensity in _rows("emoticons.tsv"):
        if token.isalpha():  # chat acronyms match any case: lol, LOL, xD, XD
            acronyms[token.lower()] = Entry(token.lower(), category, int(intensity), False, "acronym", "acronym")
        else:
            emoticons[token] = Entry(token, category, int(intensity), False, "emoticon", "emoticon")
    # Emoji in base form (no presentation selectors or skin tones: text.py drops them too),
    # from scripts/build_emoji.py; they are emoticons to the rules, the ambiguous ones
    # deciding only a sentence whose words say nothing.
    for token, _name, category, intensity, ambiguous in _rows("emoji.tsv"):
        emoticons[token] = Entry(token, category, int(intensity), ambiguous == "1", "emoji", "emoji")
    return Lexicon(Words(lines, words), phrases, emoticons, acronyms)
