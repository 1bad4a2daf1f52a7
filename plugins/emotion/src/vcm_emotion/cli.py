"""``vcm emotion analyse``: human-readable, ``--json``, or ``--jsonl`` over stdin."""

from __future__ import annotations

import argparse
import json
import sys

from vcm_core.cli_command import Command, printable
from vcm_core.errors import VcmError

MAX_LINE_CHARS = 10_000_000
#: The most bytes of stdin one read of ``--jsonl`` takes.
READ_BLOCK = 1 << 16
#: Bytes of stdin that its encoding cannot decode are kept as lone surrogates, whatever
#: the locale (Python's own choice is strict in most): the analysis goes on, and the
#: JSON shows them as \udcXX escapes.
UNDECODABLE = "surrogateescape"


def _configure(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    a = sub.add_parser("analyse", help="analyse text: an argument, or one message per stdin line with --jsonl")
    a.add_argument("text", nargs="?", help="the text (omit with --jsonl, or to read all of stdin)")
    a.add_argument("--json", action="store_true",
                   help="print the full result as JSON (an emotion of null is what the text output calls neutral: "
                        "no emotion found)")
    a.add_argument("--jsonl", action="store_true", help="one message per stdin line, one JSON object per line")
    a.add_argument("--independent", action="store_true", help="with --jsonl: reset the mood for each line")
    a.add_argument("--document", action="store_true",
                   help="document mode: per-sentence results and the distribution of emotions (read with "
                        "--perspective any unless given)")
    a.add_argument("--speaker", default="user", help="whose mood the messages feed (default: user)")
    a.add_argument("--perspective", choices=("speaker", "any"), default=None,
                   help="speaker: only the speaker's own emotions count (first person, present tense: chat; the "
                        "default); any: every clause counts (articles, posts, headlines; the default with --document)")
    a.add_argument("--dictionary", default=None, help="a domain dictionary: stock_market, or a YAML/CSV path")


def _human(result: dict) -> str:
    lines = [f"{result['emotion'] or 'neutral'} (intensity {result['intensity']}); mood "
             f"{result['mood']['emotion'] or 'neutral'} {result['mood']['intensity']}"]
    for s in result["sentences"]:
        words = ", ".join(f"{printable(w['word'])}={w['category']}{'/' + '+'.join(w['rules']) if w['rules'] else ''}"
                          for w in s["words"])
        rules = f" [{', '.join(s['rules'])}]" if s["rules"] else ""
        lines.append(f"  {s['emotion'] or 'neutral':<9} {s['intensity']}  {printable(s['text'][:70])}{rules}"
                     + (f"\n            words: {words}" if words else ""))
    return "\n".join(lines)


def _jsonl(analyser, speaker: str, independent: bool) -> None:
    """One JSON result per stdin line, a block of input at a time.

    Each read takes what has arrived, up to READ_BLOCK bytes, and its results go out in
    one write: a chat client piping a line gets its answer as soon as the line is in, and
    a file goes through in few system calls. Lines are split as text mode splits them
    (universal newlines, stdin's encoding); undecodable bytes are kept (see UNDECODABLE).
    """
    import codecs
    import io

    import orjson

    source, out = sys.stdin.buffer, sys.stdout.buffer
    decoder = io.IncrementalNewlineDecoder(codecs.getincrementaldecoder(sys.stdin.encoding)(UNDECODABLE),
                                           translate=True)
    analyse, reset, dumps, newline = analyser.analyse, analyser.reset, orjson.dumps, orjson.OPT_APPEND_NEWLINE
    partial: list[str] = []  # the start of a line that has not ended yet
    while True:
        block = source.read1(READ_BLOCK)
        text = decoder.decode(block, final=not block)
        if "\n" not in text and block:
            partial.append(text)
            continue
        lines = ("".join(partial) + text if partial else text).split("\n")
        partial = [lines.pop()]
        if not block and partial[0]:  # the last line, without its newline
            lines.append(partial[0])
        results = []
        for line in lines:
            if len(line) > MAX_LINE_CHARS:
                line = line[:MAX_LINE_CHARS]
            if independent:
                reset()
            result = analyse(line, speaker)
            try:
                # orjson writes a result several times faster than json.dumps, which took
                # about as long as the analysis itself; the lines stay compact UTF-8 JSON.
                results.append(dumps(result, option=newline))
            except orjson.JSONEncodeError:  # undecodable input bytes kept as lone surrogates
                results.append((json.dumps(result) + "\n").encode("ascii"))
        out.write(b"".join(results))
        out.flush()
        if not block:
            return


def _all_of_stdin() -> str:
    """All of stdin as text mode reads it (universal newlines), undecodable bytes kept."""
    if not hasattr(sys.stdin, "buffer"):  # a text stream put in its place (io.StringIO, in-process)
        return sys.stdin.read()
    text = sys.stdin.buffer.read().decode(sys.stdin.encoding, UNDECODABLE)
    return text.replace("\r\n", "\n").replace("\r", "\n")


def _run(args: argparse.Namespace) -> int:
    from vcm_emotion.dictionaries import make_analyser

    # A process started with a standard stream closed (``<&-``) has it as None.
    if (args.jsonl or args.text is None) and sys.stdin is None:
        raise VcmError("stdin is closed: give the text as an argument, or pipe it in (one message a line "
                       "with --jsonl)")
    if args.jsonl and sys.stdout is None:
        raise VcmError("stdout is closed: --jsonl has nowhere to write its results")
    perspective = args.perspective or ("any" if args.document else "speaker")
    analyser = make_analyser(perspective, dictionary=args.dictionary)
    if args.jsonl:
        _jsonl(analyser, args.speaker, args.independent)
        return 0
    text = args.text if args.text is not None else _all_of_stdin()
    result = analyser.analyse_document(text) if args.document else analyser.analyse(text, args.speaker)
    if args.json:
        shown = json.dumps(result, ensure_ascii=False, indent=1)
        try:
            shown.encode("utf-8")
        except UnicodeEncodeError:  # undecodable input bytes kept as lone surrogates: \u escapes
            shown = json.dumps(result, indent=1)
        print(shown)
    else:
        print(_human(result))
        if args.document:
            print("  distribution: " + ", ".join(f"{k} {v:.0%}" for k, v in result["distribution"].items() if v))
    return 0


COMMAND = Command("emotion", "the Emotion Analyser: emotions, intensity and mood from text", _configure, _run)
