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
        i = n  # the nearest of the three
        if 0 <= dot < i:
            i = dot
        if 0 <= bang < i:
            i = bang
        if 0 <= ask < i:
            i = ask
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


def _chunk_start(text: str, i: int) -> int:
    """Where the first chunk (run of non-space characters) at or after ``i`` starts, or
    the text's length: ``re.search(r"\\S", text[i:])`` without the search."""
    n = len(text)
    while i < n and text[i].isspace():
        i += 1
    return i


def _chunk_end(text: str, i: int) -> int:
    """Where the chunk starting at ``i`` ends."""
    n = len(text)
    while i < n and not text[i].isspace():
        i += 1
    return i


def split_sentences(text: str, emoticons: frozenset[str] = frozenset()) -> list[Sentence]:
    """Sentences of ``text`` with their terminal punctuation recorded.

    Only runs of ``.!?`` followed by white space (after closing quotes) are looked
    at, each once, so the time is linear in the text.
    """
    sentences: list[Sentence] = []
    n = len(text)
    begin = n - len(text.lstrip())  # the first chunk's start
    if begin == n:
        return sentences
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
        nxt_start = _chunk_start(text, end)
        nxt = text[nxt_start:_chunk_end(text, nxt_start)] if nxt_start < n else None
        run = text[run_start:run_end]
        if _ends_sentence(chunk, run, nxt, emoticons):
            sentences.append(Sentence(begin, end, text[begin:end], exclamations=run.count("!"), question="?" in run))
            if nxt is None:
                return sentences
            begin = nxt_start
    last = text.rstrip()
    if len(last) > begin:
        sentences.append(Sentence(begin, len(last), text[begin:len(last)]))
    return sentences


_TOKEN: Final = re.compile(r"[a-z0-9]+(?:['’][a-z]+)?|[,;:—-]")
#: The one-character chunks that are tokens, as _TOKEN reads them (lower case only: a
#: capital is lowered first).
_ONE_CHARACTER_TOKENS: Final = frozenset("abcdefghijklmnopqrstuvwxyz0123456789,;:—-")
# Every symbolic emoticon in the table has one of these characters; three capitals in
# a row may be shouting. Sentences with neither take the fast path.
_EMOTICON_CHARS: Final = tuple(":;=^<>_")
_CAPITALS: Final = re.compile(r"[A-Z]{3}")
#: Every byte to a space but the ASCII capitals, which become "A" (see _shouts).
_CAPITAL_MASK: Final = bytes(65 if 65 <= b <= 90 else 32 for b in range(256))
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


def _symbolic(text: str, ascii_text: bool) -> bool:
    for c in _EMOTICON_CHARS:
        if c in text:
            return True
    return not ascii_text and _has_symbols(text)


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


def _add_chunk(chunk: str, out: list[str], ascii_chunk: bool) -> None:
    """Append the tokens of one lower-case chunk (:func:`_expand` of each of
    ``_TOKEN.findall``'s), without the regular expression where the chunk is one word,
    or one with a stop or comma after it, or a lone character: most chunks are.
    ``ascii_chunk`` says the chunk is known to be ASCII."""
    if len(chunk) == 1:  # a one-letter word, or a mark spaced off ("How are you ?")
        if chunk in _ONE_CHARACTER_TOKENS:
            _expand(chunk, out)
        return
    if ascii_chunk or chunk.isascii():
        if chunk.isalnum():
            if len(chunk) <= MAX_TOKEN_CHARS and chunk not in CONTRACTIONS:
                out.append(chunk)
            else:
                _expand(chunk, out)
            return
        body, last = chunk, chunk[-1]
        if last in ".,!?":
            body = chunk[:-1]
        if body.isalnum() or ("'" in body and _contracted(body)):
            _expand(body, out)
            if last == ",":
                out.append(",")
            return
    for word in _TOKEN.findall(chunk):
        _expand(word, out)


def _shouts(text: str, ascii_text: bool) -> bool:
    """Whether ``text`` has three capitals (A-Z) in a row. An ASCII text is translated
    byte for byte (capitals to "A", all else to a space), its capitals counted (most
    sentences have one or two) and only then searched for "AAA": loops in C, where the
    regular expression would step through it one character at a time."""
    if ascii_text:
        mask = text.encode("ascii").translate(_CAPITAL_MASK)
        return mask.count(b"A") >= 3 and b"AAA" in mask
    return _CAPITALS.search(text) is not None


def _words(text: str, ascii_text: bool) -> list[str] | None:
    """The tokens of ``text`` (see :func:`_add_chunk`; ``ascii_text`` says whether it is
    ASCII); None where it has three capitals in a row (it may be shouting). The text is
    lower-cased as a whole, which is safe because no token spans white space."""
    if _shouts(text, ascii_text):
        return None
    out: list[str] = []
    for chunk in text.lower().split():
        _add_chunk(chunk, out, ascii_text)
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
    ascii_text = text.isascii()  # CPython keeps this as a flag: no scan
    if not _symbolic(text, ascii_text):
        words = _words(text, ascii_text)
        if words is not None:
            sentence.tokens = words
            return
    chunks = text.split()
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
        _add_chunk(chunk.lower(), tokens, False)




def words(text: str) -> list[str]:
    """The tokens of a short text, as the analyser sees them (for phrase keys)."""
    sentence = Sentence(0, len(text), text)
    tokenize(sentence, frozenset())
    return sentence.tokens
