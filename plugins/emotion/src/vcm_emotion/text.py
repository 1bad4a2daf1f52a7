"""Input analysis: sentences and tokens, in one linear pass over the text.

Sentences end at runs of ``.``, ``!`` and ``?``, but not at decimal points (they
sit inside a word), titles and abbreviations, initials, URLs and e-mail addresses
(unless a capitalised word follows), inside emoticons, or at an ellipsis followed
by a lower-case word. The only regular expressions match single words or plain
character classes, so no input can make them backtrack.
"""

from __future__ import annotations

import re

from vcm_emotion.words import ABBREVIATIONS, CONTRACTIONS, TITLES

_CHUNK = re.compile(r"\S+")
_CLOSERS = "\"')]}»”’"
_OPENERS = "\"'([{«“‘"
MAX_TOKEN_CHARS = 64  # longer "words" (base64, floods) are skipped: nobody types an emotion like that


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
        self.shouted: set[int] = _NO_INDICES  # token indices written in capitals; replaced when any are

    def __repr__(self) -> str:
        return f"Sentence({self.start}, {self.end}, {self.text!r})"


_NO_INDICES: set[int] = frozenset()  # type: ignore[assignment]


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


_RUN = re.compile(r"[.!?]+")
_SPACE = frozenset(" \t\n\r\f\v")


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
    for m in _RUN.finditer(text):
        end = m.end()
        while end < n and text[end] in _CLOSERS:
            end += 1
        if end < n and text[end] not in _SPACE and not text[end].isspace():
            continue
        if m.start() < begin:
            continue
        cs = m.start()
        while cs > begin and not text[cs - 1].isspace():
            cs -= 1
        chunk = text[cs:end]
        nxt_match = _CHUNK.search(text, end)
        nxt = nxt_match.group() if nxt_match else None
        run = m.group()
        if _ends_sentence(chunk, run, nxt, emoticons):
            sentences.append(Sentence(begin, end, text[begin:end], exclamations=run.count("!"), question="?" in run))
            if nxt_match is None:
                return sentences
            begin = nxt_match.start()
    last = text.rstrip()
    if len(last) > begin:
        sentences.append(Sentence(begin, len(last), text[begin:len(last)]))
    return sentences


_TOKEN = re.compile(r"[a-z0-9]+(?:['’][a-z]+)?|[,;:—-]")
# Every symbolic emoticon in the table has one of these characters; three capitals in
# a row may be shouting. Sentences with neither take the one-pass path.
_SLOW_PATH = re.compile(r"[:;=^<>_]|[A-Z]{3}")
_CONTRACTED = frozenset(CONTRACTIONS)
_TAILS = {"re": "are", "ve": "have", "ll": "will", "d": "would", "m": "am"}
# Tokenised corpora (DailyDialog among them) write "don ’ t" and "I ’ m": put the
# apostrophe back against a contraction tail so negation and person still read.
_SPACED_TAIL = re.compile(r"(?<=[a-zA-Z]) ['’] (?=(?:[tsmdTSMD]|[rR][eE]|[vV][eE]|[lL][lL])\b)")


def _expand(raw: list[str], out: list[str], text: str) -> None:
    if "'" not in text and "’" not in text and _CONTRACTED.isdisjoint(raw) \
            and (len(text) <= MAX_TOKEN_CHARS or max(map(len, raw), default=0) <= MAX_TOKEN_CHARS):
        out.extend(raw)  # most sentences: nothing to expand or skip
        return
    for word in raw:
        if len(word) > MAX_TOKEN_CHARS:
            continue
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


def tokenize(sentence: Sentence, emoticons: frozenset[str]) -> None:
    """Fill ``sentence.tokens`` (lower-case words, contractions expanded, commas kept),
    ``sentence.emoticons`` and ``sentence.shouted``.

    Most sentences hold neither emoticon characters nor capitals runs; they take one
    regular-expression pass. The others go chunk by chunk.
    """
    text = sentence.text
    if " ’ " in text or " ' " in text:
        text = _SPACED_TAIL.sub("'", text)
    tokens = sentence.tokens
    if not _SLOW_PATH.search(text):
        low = text.lower()
        _expand(_TOKEN.findall(low), tokens, low)
        return
    emos, shouted = sentence.emoticons, set()
    sentence.shouted = shouted
    for chunk in text.split():
        if chunk in emoticons:
            emos.append(chunk)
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
        low = chunk.lower()
        _expand(_TOKEN.findall(low), tokens, low)




def words(text: str) -> list[str]:
    """The tokens of a short text, as the analyser sees them (for phrase keys)."""
    sentence = Sentence(0, len(text), text)
    tokenize(sentence, frozenset())
    return sentence.tokens
