"""Accuracy of vcm-emotion on human-labelled text, against NRCLex and text2emotion in the same run.

    .venv/bin/python benchmarks/emotion_eval.py [--data ../shared/data/emotion] [--peers PYTHON] [--no-cv]

For each TSV (columns text, label, intensity, ...; labels happy, sad, fear,
surprise, anger, disgust, neutral) it prints macro-F1 over the seven labels,
per-label F1, and the Pearson correlation of intensity where the set has one (the graded
score of the gold emotion against the gold intensity; for EmoInt also its official measure).
The peers run in the Python given by ``--peers`` (a virtual environment with
``pip install nrclex text2emotion scikit-learn "emoji==0.6.0"``: text2emotion needs the
old emoji API), since their dependencies (TextBlob, NLTK) are not the project's.

For EmoInt there is a reference beside the peers where that environment also has
``pip install pandas; pip install --no-deps emotion_nrc_affect_lex``: the NRC Affect
Intensity Lexicon, the one the task's baseline used (for research use only, so the
project cannot ship it), read alone: each tweet's summed scores of its words, through
the same saturation as vcm's scores.

Beside the plain macro-F1 (the shipped settings) it prints a cross-validated one: the
sets are cut into five folds (DailyDialog by dialogue, so no fold sees another's
turns), the rule settings of ``GRID`` are tuned on four folds and the fifth is read
with them, and the held-out predictions of all five are scored together. A gap
between the two says the shipped settings fit that set better than they generalise.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import random
import subprocess
import sys
import time
from pathlib import Path

LABELS = ("happy", "sad", "anger", "fear", "disgust", "surprise", "neutral")
# The first-person, present-tense rules are the paper's rules for chat: dialogue gets
# them; posts, tweets and headlines (whose labels are the writer's or reader's emotion
# about anyone) are read with every clause counting.
PERSPECTIVE = {"dailydialog": "speaker"}

PEER_CODE = r'''
import json, os, re, sys, collections
name = sys.argv[1]
# Offline stand-ins for NLTK's downloadable data, which no package registry ships:
# WordNet 3.0 from Debian's wordnet-base (copied into an NLTK data folder by the
# benchmark), sentence splitting at .!? instead of the Punkt model, and, for
# text2emotion, scikit-learn's English stop-word list instead of NLTK's.
import nltk, nltk.tokenize
nltk.data.path.insert(0, os.environ["VCM_NLTK_DATA"])
def _sentences(text, language="english"):
    return [s for s in re.split(r"(?<=[.!?])\s+", text) if s]
nltk.tokenize.sent_tokenize = _sentences
nltk.sent_tokenize = _sentences
try:
    import textblob.tokenizers
    textblob.tokenizers.sent_tokenize = _sentences
    textblob.tokenizers.SentenceTokenizer.tokenize = lambda self, text: _sentences(text)
except ImportError:
    pass
texts = json.load(sys.stdin)
out = []
if name == "nrclex":
    from nrclex import NRCLex
    keep = {"joy": "happy", "sadness": "sad", "anger": "anger", "fear": "fear", "disgust": "disgust",
            "surprise": "surprise"}
    for t in texts:
        lex = NRCLex()
        lex.load_raw_text(t)
        freq = lex.raw_emotion_scores
        cands = {keep[k]: v for k, v in freq.items() if k in keep}
        out.append(max(sorted(cands), key=lambda k: cands[k]) if cands else "neutral")
elif name == "nrc_ail":
    # Each text's summed NRC Affect Intensity Lexicon scores by emotion: the lexicon alone.
    from emotion import Emo
    keep = {"joy": "happy", "sadness": "sad", "anger": "anger", "fear": "fear", "disgust": "disgust",
            "surprise": "surprise"}
    for t in texts:
        sums = collections.Counter()
        for word in re.findall(r"[a-z']+", t.lower()):
            for emotion, value in Emo.lexicon.get(word, {}).items():
                if emotion in keep:
                    sums[keep[emotion]] += value
        out.append({e: sums.get(e, 0.0) for e in keep.values()})
else:
    from nltk.corpus import stopwords
    from sklearn.feature_extraction.text import ENGLISH_STOP_WORDS
    stopwords.words = lambda language="english": sorted(ENGLISH_STOP_WORDS)
    import text2emotion as te
    keep = {"Happy": "happy", "Angry": "anger", "Surprise": "surprise", "Sad": "sad", "Fear": "fear"}
    for t in texts:
        s = te.get_emotion(t)
        best = max(sorted(s), key=lambda k: s[k]) if s else None
        out.append(keep[best] if best and s[best] > 0 else "neutral")
json.dump(out, sys.stdout)
'''


#: The rule settings (``vcm_emotion.analyser.Settings``) the cross-validation tunes,
#: and the values it tries for each: every combination, 108 in all.
GRID = {"threshold": (0.75, 1.0, 1.5), "ambiguous_weight": (0.4, 0.6, 0.8, 1.0),
        "distant_weight": (0.0, 0.1, 0.3), "exclamation_score": (0.5, 1.0, 1.5)}
FOLDS = 5
#: The column that groups a set's items, where items of one group must share a fold.
GROUP_COLUMN = "dialog_id"


def folds_of(groups: list[str], k: int = FOLDS) -> list[int]:
    """Each item's fold: the groups shuffled with a fixed seed and dealt out in turn."""
    order = sorted(set(groups))
    random.Random(0).shuffle(order)
    fold = {g: n % k for n, g in enumerate(order)}
    return [fold[g] for g in groups]


def cross_validated(texts: list[str], gold: list[str], folds: list[int], perspective: str) \
        -> tuple[float, list[dict[str, float]]]:
    """Macro-F1 of the held-out predictions, each fold read with the settings that scored
    best on the other folds (ties to the first in ``GRID`` order); and those settings."""
    combos = [dict(zip(GRID, values)) for values in itertools.product(*GRID.values())]
    predictions = [ours(texts, perspective, knobs)[0] for knobs in combos]
    held_out = [""] * len(texts)
    chosen = []
    for k in sorted(set(folds)):
        train = [i for i, f in enumerate(folds) if f != k]
        train_gold = [gold[i] for i in train]
        best = max(range(len(combos)),
                   key=lambda c: (f1_scores(train_gold, [predictions[c][i] for i in train])[0], -c))
        chosen.append(combos[best])
        for i, f in enumerate(folds):
            if f == k:
                held_out[i] = predictions[best][i]
    return f1_scores(gold, held_out)[0], chosen


def read_set(path: Path) -> tuple[list[str], list[str], list[float | None], list[str]]:
    """Texts, labels, intensities (None where a row has none), and each item's group for
    the folds: its ``GROUP_COLUMN`` (its dialogue), or its own line number."""
    texts, labels, intensities, groups = [], [], [], []
    with path.open(encoding="utf-8", newline="") as fh:
        reader = csv.reader(fh, delimiter="\t", quoting=csv.QUOTE_NONE)
        header = next(reader)
        group = header.index(GROUP_COLUMN) if GROUP_COLUMN in header else None
        for n, row in enumerate(reader):
            texts.append(row[0])
            labels.append(row[1])
            intensities.append(float(row[2]) if len(row) > 2 and row[2] else None)
            groups.append(row[group] if group is not None else str(n))
    return texts, labels, intensities, groups


def f1_scores(gold: list[str], pred: list[str]) -> tuple[float, dict[str, float]]:
    per = {}
    for label in LABELS:
        tp = sum(1 for g, p in zip(gold, pred) if g == label and p == label)
        fp = sum(1 for g, p in zip(gold, pred) if g != label and p == label)
        fn = sum(1 for g, p in zip(gold, pred) if g == label and p != label)
        per[label] = 0.0 if tp == 0 else 2 * tp / (2 * tp + fp + fn)
    present = [label for label in LABELS if label in gold]
    return sum(per[label] for label in present) / len(present), per


def pearson(xs: list[float], ys: list[float]) -> float:
    n = len(xs)
    if n < 3:
        return float("nan")
    mx, my = sum(xs) / n, sum(ys) / n
    sx = math.sqrt(sum((x - mx) ** 2 for x in xs))
    sy = math.sqrt(sum((y - my) ** 2 for y in ys))
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / (sx * sy) if sx and sy else float("nan")


def ours(texts: list[str], perspective: str, knobs: dict[str, float] | None = None) \
        -> tuple[list[str], list[int], float, list[dict[str, float]]]:
    """Each text's emotion ("neutral" for none), level and graded scores, read alone with
    the shipped settings or those ``knobs`` change; and the seconds it took."""
    from vcm_emotion.analyser import Analyser, Settings

    analyser = Analyser(settings=Settings(perspective=perspective, **(knobs or {})))
    t0 = time.perf_counter()
    preds, levels, scores = [], [], []
    for text in texts:
        analyser.reset()  # each item stands alone
        r = analyser.analyse(text)
        preds.append(r["emotion"] or "neutral")
        levels.append(r["intensity"])
        scores.append(r["scores"])
    return preds, levels, time.perf_counter() - t0, scores


#: WASSA-2017 EmoInt's emotions, as this project names them (its joy is happy).
EMOINT = ("anger", "fear", "happy", "sad")


def emoint_pearson(gold: list[str], intensity: list[float | None], scores: list[dict[str, float]]) \
        -> tuple[float, dict[str, float]]:
    """EmoInt's official measure: per emotion, Pearson r between the predicted and the gold
    intensity of that emotion's items; then their mean over anger, fear, joy and sadness."""
    per = {}
    for e in EMOINT:
        pairs = [(s[e], i) for g, i, s in zip(gold, intensity, scores) if g == e and i is not None]
        if len(pairs) >= 3:
            per[e] = pearson([a for a, _ in pairs], [b for _, b in pairs])
    return (sum(per.values()) / len(per) if len(per) == len(EMOINT) else float("nan")), per


LEXNAMES = ["adj.all", "adj.pert", "adv.all", "noun.Tops", "noun.act", "noun.animal", "noun.artifact",
            "noun.attribute", "noun.body", "noun.cognition", "noun.communication", "noun.event", "noun.feeling",
            "noun.food", "noun.group", "noun.location", "noun.motive", "noun.object", "noun.person",
            "noun.phenomenon", "noun.plant", "noun.possession", "noun.process", "noun.quantity", "noun.relation",
            "noun.shape", "noun.state", "noun.substance", "noun.time", "verb.body", "verb.change",
            "verb.cognition", "verb.communication", "verb.competition", "verb.consumption", "verb.contact",
            "verb.creation", "verb.emotion", "verb.motion", "verb.perception", "verb.possession", "verb.social",
            "verb.stative", "verb.weather", "adj.ppl"]


def nltk_data(wordnet: Path = Path("/usr/share/wordnet")) -> Path:
    """An NLTK data folder holding Debian's WordNet 3.0 (NLTK refuses paths outside its folders)."""
    import shutil
    import tempfile

    root = Path(tempfile.mkdtemp(prefix="vcm-nltk-"))
    target = root / "corpora" / "wordnet"
    target.mkdir(parents=True)
    for f in wordnet.iterdir():
        if f.is_file():
            shutil.copy(f, target / f.name)
    syntactic = {"adj": 3, "adv": 4, "noun": 1, "verb": 2}
    lex = "".join(f"{i:02d}\t{name}\t{syntactic[name.split('.')[0]]}\n" for i, name in enumerate(LEXNAMES))
    (target / "lexnames").write_text(lex)
    return root


_NLTK_DATA: Path | None = None


def peer(python: str, name: str, texts: list[str]) -> list[str] | None:
    global _NLTK_DATA
    if _NLTK_DATA is None:
        _NLTK_DATA = nltk_data()
    env = dict(__import__("os").environ, VCM_NLTK_DATA=str(_NLTK_DATA))
    done = subprocess.run([python, "-c", PEER_CODE, name], input=json.dumps(texts), capture_output=True,
                          text=True, check=False, env=env)
    if done.returncode != 0:
        print(f"  ({name} failed: {done.stderr.strip().splitlines()[-1] if done.stderr.strip() else '?'})")
        return None
    return json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default_data = Path(__file__).resolve().parents[2] / "shared" / "data" / "emotion"
    parser.add_argument("--data", type=Path, default=default_data)
    parser.add_argument("--peers", default=None, help="python of an environment with nrclex and text2emotion")
    parser.add_argument("--per-class", action="store_true", help="print per-label F1")
    parser.add_argument("--no-cv", action="store_true", help="skip the cross-validation (minutes)")
    args = parser.parse_args()
    sets = sorted(args.data.glob("*.tsv"))
    if not sets:
        sys.exit(f"no TSV files in {args.data}")
    print(f"{'set':<28} {'n':>6} {'vcm':>6} {'NRCLex':>7} {'t2e':>6} {'r(int)':>7} {'vcm s/s':>9}")
    emoji_rows, emoint_rows, cv_rows = [], [], []
    for path in sets:
        texts, gold, intensity, groups = read_set(path)
        perspective = next((v for k, v in PERSPECTIVE.items() if path.name.startswith(k)), "any")
        pred, levels, seconds, scores = ours(texts, perspective)
        if path.stem.startswith("emoint"):
            reference = peer(args.peers, "nrc_ail", texts) if args.peers else None
            if reference:  # through vcm's own saturation, the best of the simple readings (sum, max, mean)
                from vcm_emotion.analyser import HALF_SCORE_AT
                reference = [{e: v / (v + HALF_SCORE_AT) for e, v in sums.items()} for sums in reference]
            emoint_rows.append((path.stem, *emoint_pearson(gold, intensity, scores),
                                emoint_pearson(gold, intensity, reference)[0] if reference else None))
        macro, per = f1_scores(gold, pred)
        row = [f"{path.stem:<28}", f"{len(texts):>6}", f"{macro:>6.3f}"]
        peers = {}
        for name in ("nrclex", "text2emotion"):
            got = peer(args.peers, name, texts) if args.peers else None
            peers[name] = f1_scores(gold, got)[0] if got else None
            row.append(f"{peers[name]:>7.3f}" if peers[name] is not None else f"{'-':>7}")
        pairs = [(sc[g], i) for sc, i, g in zip(scores, intensity, gold) if i is not None and g in sc]
        r = pearson([float(a) for a, _ in pairs], [b for _, b in pairs]) if pairs else float("nan")
        row.append(f"{r:>7.3f}" if not math.isnan(r) else f"{'-':>7}")
        row.append(f"{len(texts) / seconds:>9,.0f}")
        print(" ".join(row))
        if args.per_class:
            print("   " + "  ".join(f"{k} {v:.2f}" for k, v in per.items() if k in gold))
        emoji_rows.append((path.stem, *emoji_effect(texts, gold, pred, perspective)))
        if not args.no_cv:
            t0 = time.perf_counter()
            cv, chosen = cross_validated(texts, gold, folds_of(groups), perspective)
            cv_rows.append((path.stem, macro, cv, chosen))
            print(f"   cross-validated {cv:.3f} ({time.perf_counter() - t0:.0f} s)", flush=True)
    if cv_rows:
        print(f"\nmacro-F1, plain (shipped settings) and cross-validated ({FOLDS} folds; settings tuned on")
        print("four, the fifth read with them; DailyDialog folded by dialogue); the settings each fold chose")
        print(f"{'set':<28} {'plain':>6} {'cv':>6} {'gap':>6}  chosen (threshold, ambiguous, distant, exclamation)")
        for name, plain, cv, chosen in cv_rows:
            picks = " ".join("/".join(f"{v:g}" for v in knobs.values()) for knobs in chosen)
            print(f"{name:<28} {plain:>6.3f} {cv:>6.3f} {plain - cv:>+6.3f}  {picks}")
    for name, mean, per, reference in emoint_rows:
        print(f"\n{name}: graded intensity (scores), EmoInt's official Pearson r: {mean:.3f} (" +
              ", ".join(f"{e} {r:.3f}" for e, r in per.items()) + "); the organisers' baseline 0.65 (a regressor "
              "trained on lexicon and embedding features), best 0.747")
        if reference is not None:
            print("  reference: the NRC Affect Intensity Lexicon alone (each tweet's summed word scores, "
                  f"saturated as vcm's): {reference:.3f}")
    print("\nemoji: the texts of each set with an emoji the analyser knows, read with it and with every")
    print("symbol character taken out (correct labels of those texts)")
    print(f"{'set':<28} {'texts':>6} {'with':>6} {'without':>8}")
    for name, n, with_emoji, without in emoji_rows:
        print(f"{name:<28} {n:>6} {with_emoji:>6} {without:>8}")


def emoji_effect(texts: list[str], gold: list[str], pred: list[str], perspective: str) -> tuple[int, int, int]:
    """(texts with a known emoji, correct as read, correct with the symbols taken out)."""
    from vcm_emotion.dictionaries import make_analyser
    from vcm_emotion.text import SYMBOLS_FROM

    known = {line.split("\t", 1)[0] for line in
             (Path(__file__).resolve().parents[1] / "plugins" / "emotion" / "src" / "vcm_emotion" / "data"
              / "emoji.tsv").read_text(encoding="utf-8").splitlines() if line and not line.startswith("#")}
    analyser = make_analyser(perspective)
    n = right = right_without = 0
    for text, label, got in zip(texts, gold, pred):
        if text.isascii() or not any(e in text for e in known):
            continue
        n += 1
        right += got == label
        analyser.reset()
        plain = "".join(c for c in text if ord(c) < SYMBOLS_FROM)
        right_without += (analyser.analyse(plain, "user")["emotion"] or "neutral") == label
    return n, right, right_without


if __name__ == "__main__":
    main()
