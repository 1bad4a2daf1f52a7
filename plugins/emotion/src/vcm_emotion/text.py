"""Input analysis: sentences and tokens, in one linear pass over the text.

Sentences end at runs of ``.``, ``!`` and ``?``, but not at decimal points (they
sit inside a word), titles and abbreviations, initials, URLs and e-mail addresses
(unless a capitalised word follows), inside emoticons, or at an ellipsis followed
by a lower-case word. The only regular expressions match single words or plain
character classes, so no input can make them backtrack.
"""

from __future__ import annotations

import re
from collections.abc import Set as AbstractSet
from typing import Final

from vcm_emotion.words import ABBREVIATIONS, CONTRACTIONS, TITLES

_CHUNK: Final = re.compile(r"\S+")
_CLOSERS: Final = "\"')]}»”’"
_OPENERS: Final = "\"'([{«“‘"
MAX_TOKEN_CHARS: Final = 64  # longer "words" (base64, floods) are skipped: nobody types an emotion like that


class Sentence:
    """A sentence span with its tokens and what ended it."""

    # Slots and plain assignments: a chat message makes one or two of these, and a
    # dataclass with default factories cost a tenth of the analyser's time.
    __slots__ = ("start", "end", "text", "exclamations", "question", "tokens", "emoticons", "shouted")

    def __init__(self, start: int, end: int, text: str, exclamations: int = 0, question: bool = False) -> None:
        self.start, self.end, self.text = start, end, text
        self.exclamations, self.question = exclamations, question
        self.tokens: list[str] = []
        self.emoticons: list[str] = []
        self.shouted: AbstractSet[int] = _NO_INDICES  # token indices written in capitals; replaced when any are

    def __repr__(self) -> str:
        return f"Sentence({self.start}, {self.end}, {self.text!r})"


_NO_INDICES: Final[frozenset[int]] = frozenset()


def _is_url_or_email(chunk: str) -> bool:
    return "://" in chunk or chunk.lower().startswith("www.") or ("@" in chunk and "." in chunk.split("@")[-1])


def _ends_sentence(chunk: str, run: str, next_chunk: str | None, emoticons: frozenset[str]) -> bool:
    if not run:
        return False
    if chunk in emoticons:
        return False
    if "!" in run or "?" in run:
        return True
    capital_next = next_chunk is None or next_chunk.lstrip(_OPENERS)[:1].isupper()
    body = chunk.rstrip(_CLOSERS)[: -len(run)].lstrip(_OPENERS)
    word = body.lower()
    if len(run) >= 2:  # an ellipsis
        return capital_next
    if word in TITLES:
        return False
    if _is_url_or_email(body) or word in ABBREVIATIONS or "." in word:
        return capital_next  # "J.R.R." / "e.g." / "example.com." end only before a capital
    if len(body) == 1 and body.isalpha() and body.isupper():
        return next_chunk is None  # an initial: "J. Smith"
    return True


def _runs(text: str) -> list[tuple[int, int]]:
    """(start, end) of each run of ``.!?`` (``re.finditer("[.!?]+")``, by ``str.find``,
    which is several times faster on chat lines)."""
    spans: list[tuple[int, int]] = []
    n = len(text)
    dot, bang, ask = text.find("."), text.find("!"), text.find("?")
    while True:
        i = n
        for k in (dot, bang, ask):
            if 0 <= k < i:
                i = k
        if i == n:
            return spans
        j = i + 1
        while j < n and text[j] in ".!?":
            j += 1
        spans.append((i, j))
        if 0 <= dot < j:
            dot = text.find(".", j)
        if 0 <= bang < j:
            bang = text.find("!", j)
        if 0 <= ask < j:
            ask = text.find("?", j)


_SPACE: Final = frozenset(" \t\n\r\f\v")


def split_sentences(text: str, emoticons: frozenset[str] = frozenset()) -> list[Sentence]:
    """Sentences of ``text`` with their terminal punctuation recorded.

    Only runs of ``.!?`` followed by white space (after closing quotes) are looked
    at, each once, so the time is linear in the text.
    """
    sentences: list[Sentence] = []
    n = len(text)
    first = _CHUNK.search(text)
    if first is None:
        return sentences
    begin = first.start()
    for run_start, run_end in _runs(text):
        end = run_end
        while end < n and text[end] in _CLOSERS:
            end += 1
        if end < n and text[end] not in _SPACE and not text[end].isspace():
            continue
        if run_start < begin:
            continue
        cs = run_start
        while cs > begin and not text[cs - 1].isspace():
            cs -= 1
        chunk = text[cs:end]
        nxt_match = _CHUNK.search(text, end)
        nxt = nxt_match.group() if nxt_match else None
        run = text[run_start:run_end]
        if _ends_sentence(chunk, run, nxt, emoticons):
            sentences.append(Sentence(begin, end, text[begin:end], exclamations=run.count("!"), question="?" in run))
            if nxt_match is None:
                return sentences
            begin = nxt_match.start()
    last = text.rstrip()
    if len(last) > begin:
        sentences.append(Sentence(begin, len(last), text[begin:len(last)]))
    return sentences


_TOKEN: Final = re.compile(r"[a-z0-9]+(?:['’][a-z]+)?|[,;:—-]")
# Every symbolic emoticon in the table has one of these characters; three capitals in
# a row may be shouting. Sentences with neither take the fast path.
_EMOTICON_CHARS: Final = ":;=^<>_"
_CAPITALS: Final = re.compile(r"[A-Z]{3}")
_TAILS: Final = {"re": "are", "ve": "have", "ll": "will", "d": "would", "m": "am"}
# Tokenised corpora (DailyDialog among them) write "don ’ t" and "I ’ m": put the
# apostrophe back against a contraction tail so negation and person still read.
_SPACED_TAIL: Final = re.compile(r"(?<=[a-zA-Z]) ['’] (?=(?:[tsmdTSMD]|[rR][eE]|[vV][eE]|[lL][lL])\b)")


def _expand(word: str, out: list[str]) -> None:
    """Append a token, with its contraction expanded ("don't" -> do, not); tokens too
    long to be a word are left out."""
    if len(word) > MAX_TOKEN_CHARS:
        return
    if "'" in word or "’" in word:
        word = word.replace("’", "'")
        if word in CONTRACTIONS:
            out.extend(CONTRACTIONS[word])
        elif word.endswith("n't"):
            out.extend((word[:-3], "not"))
        else:
            base, _, tail = word.partition("'")
            out.append(base)
            if tail in _TAILS:
                out.append(_TAILS[tail])
    elif word in CONTRACTIONS:
        out.extend(CONTRACTIONS[word])
    else:
        out.append(word)


def _symbolic(text: str) -> bool:
    for c in _EMOTICON_CHARS:
        if c in text:
            return True
    return not text.isascii() and _has_symbols(text)


#: Code points from here up are symbols (arrows, dingbats, emoji), never letters of a word.
SYMBOLS_FROM: Final = 0x2190
#: Dropped before an emoji is looked up: the presentation selectors and the five skin
#: tones (an emoji means the same in each), as scripts/build_emoji.py drops them.
EMOJI_DROPPED: Final = frozenset("\ufe0e\ufe0f" + "".join(chr(c) for c in range(0x1F3FB, 0x1F400)))
_ZWJ: Final = "\u200d"
#: The longest emoji sequence looked up, in code points (zero-width-joined ones included).
_EMOJI_MAX: Final = 8


def _has_symbols(text: str) -> bool:
    for c in text:
        if ord(c) >= SYMBOLS_FROM:
            return True
    return False


def _emoji(chunk: str, table: AbstractSet[str], out: list[str]) -> str:
    """Append to ``out`` the emoji of ``chunk`` that ``table`` knows, longest sequence
    first and in base form, and return the chunk's other characters (its word part; other
    symbols and the joiners between emoji are left out)."""
    base = "".join([c for c in chunk if c not in EMOJI_DROPPED])
    rest: list[str] = []
    i, n = 0, len(base)
    while i < n:
        c = base[i]
        if c == _ZWJ:
            i += 1
            continue
        if ord(c) < SYMBOLS_FROM:
            rest.append(c)
            i += 1
            continue
        step = 1  # a symbol the table does not know: not part of a word either
        for size in range(min(_EMOJI_MAX, n - i), 0, -1):
            if base[i:i + size] in table:
                out.append(base[i:i + size])
                step = size
                break
        i += step
    return "".join(rest)


def _contracted(body: str) -> bool:
    """Whether an ASCII chunk is one token of the form ``[a-z0-9]+'[a-z]+`` ("don't")."""
    head, _, rest = body.partition("'")
    return head.isalnum() and rest.isalpha()


def _words(chunks: list[str]) -> list[str] | None:
    """The tokens of the lower-case text these chunks were split from, expanded
    (:func:`_expand` of each of ``_TOKEN.findall``'s; no token spans white space),
    without the regular expression for plain words: most chunks are one, or one with a
    stop or comma after it. None where a chunk has three capitals in a row (it may be
    shouting)."""
    out: list[str] = []
    for chunk in chunks:
        if not chunk.islower():
            # A run of three capitals puts two after the first character: capitalised
            # words are told apart without a search.
            if len(chunk) >= 3 and not chunk[1:].islower() and _CAPITALS.search(chunk) is not None:
                return None
            chunk = chunk.lower()
        if chunk.isascii():
            if chunk.isalnum():
                if len(chunk) <= MAX_TOKEN_CHARS and chunk not in CONTRACTIONS:
                    out.append(chunk)
                else:
                    _expand(chunk, out)
                continue
            body, last = chunk, chunk[-1]
            if last in ".,!?" and len(chunk) > 1:
                body = chunk[:-1]
            if body.isalnum() or ("'" in body and _contracted(body)):
                _expand(body, out)
                if last == "," and body is not chunk:
                    out.append(",")
                continue
        for word in _TOKEN.findall(chunk):
            _expand(word, out)
    return out


def tokenize(sentence: Sentence, emoticons: frozenset[str]) -> None:
    """Fill ``sentence.tokens`` (lower-case words, contractions expanded, commas kept),
    ``sentence.emoticons`` and ``sentence.shouted``.

    Most sentences hold neither emoticon characters nor capitals runs; they take the
    fast path. The others go chunk by chunk, looking for emoticons and shouting.
    """
    text = sentence.text
    if " ’ " in text or " ' " in text:
        text = _SPACED_TAIL.sub("'", text)
    tokens = sentence.tokens
    chunks = text.split()
    if not _symbolic(text):
        words = _words(chunks)
        if words is not None:
            sentence.tokens = words
            return
    emos = sentence.emoticons
    shouted: set[int] = set()
    sentence.shouted = shouted
    for chunk in chunks:
        if chunk in emoticons:
            emos.append(chunk)
            continue
        if not chunk.isascii() and _has_symbols(chunk):
            chunk = _emoji(chunk, emoticons, emos)
            if not chunk:
                continue
        stripped = chunk.rstrip(".,!?;:")
        if stripped in emoticons:
            emos.append(stripped)
            continue
        # An emoticon stuck to a word: "great:)"
        for k in (4, 3, 2):
            if len(stripped) > k and stripped[-k:] in emoticons and not stripped[-k:].isalnum():
                emos.append(stripped[-k:])
                chunk = stripped[:-k]
                break
        if len(chunk) > MAX_TOKEN_CHARS:
            continue
        if chunk.isupper() and sum(c.isalpha() for c in chunk) >= 3:
            shouted.add(len(tokens))
        for word in _TOKEN.findall(chunk.lower()):
            _expand(word, tokens)




def words(text: str) -> list[str]:
    """The tokens of a short text, as the analyser sees them (for phrase keys)."""
    sentence = Sentence(0, len(text), text)
    tokenize(sentence, frozenset())
    return sentence.tokens
