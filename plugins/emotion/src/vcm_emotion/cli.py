"""``vcm emotion analyse``: human-readable, ``--json``, or ``--jsonl`` over stdin."""

from __future__ import annotations

import argparse
import json
import sys

from vcm_core.cli_command import Command, printable

MAX_LINE_CHARS = 10_000_000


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


def _run(args: argparse.Namespace) -> int:
    from vcm_emotion.component import make_analyser

    perspective = args.perspective or ("any" if args.document else "speaker")
    analyser = make_analyser(perspective, dictionary=args.dictionary)
    if args.jsonl:
        import orjson

        # orjson writes a result several times faster than json.dumps, which took about
        # as long as the analysis itself; the lines stay compact UTF-8 JSON.
        out = sys.stdout.buffer
        for line in sys.stdin:
            text = line.rstrip("\n")
            if len(text) > MAX_LINE_CHARS:
                text = text[:MAX_LINE_CHARS]
            if args.independent:
                analyser.reset()
            result = analyser.analyse(text, args.speaker)
            try:
                out.write(orjson.dumps(result, option=orjson.OPT_APPEND_NEWLINE))
            except orjson.JSONEncodeError:  # undecodable input bytes kept as lone surrogates
                out.write((json.dumps(result) + "\n").encode("ascii"))
        out.flush()
        return 0
    text = args.text if args.text is not None else sys.stdin.read()
    result = analyser.analyse_document(text) if args.document else analyser.analyse(text, args.speaker)
    if args.json:
        print(json.dumps(result, ensure_ascii=False, indent=1))
    else:
        print(_human(result))
        if args.document:
            print("  distribution: " + ", ".join(f"{k} {v:.0%}" for k, v in result["distribution"].items() if v))
    return 0


COMMAND = Command("emotion", "the Emotion Analyser: emotions, intensity and mood from text", _configure, _run)
