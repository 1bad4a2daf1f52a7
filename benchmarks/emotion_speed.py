"""Speed of vcm-emotion against VADER measured in the same run.

    .venv/bin/python benchmarks/emotion_speed.py --peers /path/to/venv/bin/python

Prints sentences/s for vcm-emotion and for VADER (vaderSentiment, run in the peer
environment, timed inside it on the same sentences), per-message latency
percentiles on real dialogue lines, and the time of a 100,000-word article.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from emotion_eval import read_set  # noqa: E402

VADER_CODE = r'''
import json, sys, time
from vaderSentiment.vaderSentiment import SentimentIntensityAnalyzer
texts = json.load(sys.stdin)
a = SentimentIntensityAnalyzer()
for t in texts[:500]:
    a.polarity_scores(t)
t0 = time.perf_counter()
for t in texts:
    a.polarity_scores(t)
print(len(texts) / (time.perf_counter() - t0))
'''

#: VADER as a whole process over lines of stdin, as ``vcm emotion analyse --jsonl`` runs.
VADER_LINES = r'''
import json, sys
from vaderSentiment.vaderSentiment import SentimentIntensityAnalyzer
a = SentimentIntensityAnalyzer()
out = sys.stdout
for line in sys.stdin:
    out.write(json.dumps(a.polarity_scores(line.rstrip("\\n"))) + "\\n")
'''


def whole_processes(texts: list[str], peers: str | None, rounds: int = 3) -> None:
    """Start-up (one short message) and whole-process throughput (every line through
    ``--jsonl --independent``), each as separate processes in turn with VADER's."""
    import tempfile

    vcm = [str(Path(sys.executable).with_name("vcm")), "emotion", "analyse"]
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False, encoding="utf-8") as f:
        f.write("\n".join(t.replace("\n", " ") for t in texts) + "\n")
        lines = Path(f.name)

    def timed(argv: list[str], stdin: Path | None = None) -> float:
        t0 = time.perf_counter()
        with (stdin.open("rb") if stdin else open(os.devnull, "rb")) as src:
            subprocess.run(argv, stdin=src, stdout=subprocess.DEVNULL, check=True)
        return time.perf_counter() - t0

    starts = {"vcm": [], "VADER": []}
    runs = {"vcm": [], "VADER": []}
    for _ in range(rounds * 3):
        starts["vcm"].append(timed([*vcm, "I am so happy to see you!"]))
        if peers:
            starts["VADER"].append(timed([peers, "-c", VADER_LINES.replace("for line in sys.stdin", "for line in "
                                                                          "['I am so happy to see you!']")]))
    for _ in range(rounds):  # in turn, so that each round's pair meets the same machine
        runs["vcm"].append(timed([*vcm, "--jsonl", "--independent"], lines))
        if peers:
            runs["VADER"].append(timed([peers, "-c", VADER_LINES], lines))
    lines.unlink()
    print(f"start-up, one message as a whole process: vcm {1000 * statistics.median(starts['vcm']):.0f} ms"
          + (f", VADER {1000 * statistics.median(starts['VADER']):.0f} ms" if peers else "")
          + f" (median of {len(starts['vcm'])}; goal for vcm: 150 ms)")
    ours = len(texts) / statistics.median(runs["vcm"])
    line = f"whole process, {len(texts):,} lines through --jsonl --independent: vcm {ours:,.0f} lines/s"
    if peers:
        theirs = len(texts) / statistics.median(runs["VADER"])
        ratios = sorted(v / o for o, v in zip(runs["vcm"], runs["VADER"]))
        line += (f", VADER {theirs:,.0f} lines/s (medians); ratio {statistics.median(ratios):.2f}x, the median "
                 f"of {len(ratios)} rounds' own ({ratios[0]:.2f}-{ratios[-1]:.2f}x; goal 2.5x)")
    print(line)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default_data = Path(__file__).resolve().parents[2] / "shared" / "data" / "emotion"
    parser.add_argument("--data", type=Path, default=default_data)
    parser.add_argument("--peers", default=None, help="python of an environment with vaderSentiment")
    parser.add_argument("--rounds", type=int, default=5, help="turns each side takes")
    args = parser.parse_args()
    from vcm_emotion.analyser import Analyser

    texts: list[str] = []
    for path in sorted(args.data.glob("*.tsv")):
        texts += read_set(path)[0]
    dialogue = read_set(args.data / "dailydialog_validation.tsv")[0]

    def ours_once() -> tuple[Analyser, float]:
        analyser = Analyser()  # fresh: words are classified as they are first seen, as in a real run
        for t in texts[:500]:
            analyser.analyse(t)
        t0 = time.perf_counter()
        for t in texts:
            analyser.analyse(t)
        return analyser, len(texts) / (time.perf_counter() - t0)

    # This machine's speed drifts by a third between runs, so the two take turns, and
    # the ratio is the median of each round's own ratio.
    rounds = []
    for _ in range(args.rounds):
        a, ours = ours_once()
        vader = None
        if args.peers:
            done = subprocess.run([args.peers, "-c", VADER_CODE], input=json.dumps(texts), capture_output=True,
                                  text=True, check=True)
            vader = float(done.stdout.strip())
        rounds.append((ours, vader))
    print(f"messages: {len(texts):,} from the four dev sets, {args.rounds} rounds taking turns")
    for k, (ours, vader) in enumerate(rounds, start=1):
        line = f"round {k}: vcm-emotion {ours:>8,.0f} messages/s"
        if vader:
            line += f", VADER {vader:>8,.0f} messages/s, ratio {ours / vader:.2f}x"
        print(line)
    ours_med = statistics.median(r[0] for r in rounds)
    print(f"vcm-emotion  {ours_med:>10,.0f} messages/s (median)")
    if args.peers:
        vader_med = statistics.median(r[1] for r in rounds)
        ratio = statistics.median(r[0] / r[1] for r in rounds)
        print(f"VADER        {vader_med:>10,.0f} messages/s (median)   ratio {ratio:.2f}x (median of rounds)")

    latencies = []
    for t in dialogue:
        s = time.perf_counter()
        a.analyse(t, "chat")
        latencies.append(time.perf_counter() - s)
    latencies.sort()

    def pct(p: float) -> float:
        return latencies[min(len(latencies) - 1, int(p * len(latencies)))] * 1000

    print(f"chat latency (DailyDialog lines, mood kept): p50 {pct(0.5):.3f} ms, p99 {pct(0.99):.3f} ms, "
          f"max {latencies[-1] * 1000:.3f} ms")

    words: list[str] = []
    while len(words) < 100_000:
        for t in texts:
            words += t.split()
            if len(words) >= 100_000:
                break
    article = " ".join(words[:100_000])
    t0 = time.perf_counter()
    doc = Analyser().analyse_document(article)
    print(f"100,000-word article: {time.perf_counter() - t0:.2f} s, {len(doc['sentences']):,} sentences")
    whole_processes(texts, args.peers, args.rounds)


if __name__ == "__main__":
    main()
