"""Build vcm-emotion's lexicon, reproducibly, from sources that allow redistribution.

    python plugins/emotion/scripts/build_lexicon.py [--wordnet /usr/share/wordnet] [--vader PATH]

Inputs: the team's seed words (lexicon_sources/seeds.tsv), expanded through
WordNet 3.0 (Debian's ``wordnet-base``, Princeton's permissive licence): the
lemmas of each seed's first senses, adjectives' "similar to" neighbours and
derivationally related forms; then regular and irregular inflections, less the
team's stoplist (lexicon_sources/stoplist.tsv: words with no emotion in everyday
use, whatever WordNet relates them to). VADER's
MIT-licensed lexicon (``vader_lexicon.txt`` from the ``vaderSentiment`` wheel,
fetched with ``pip download`` when no path is given) sets the intensity of derived
words and vetoes words whose valence contradicts their category. Output:
``src/vcm_emotion/data/lexicon.tsv`` (word, pos, category, intensity, ambiguous,
source), sorted, so the same inputs give the same file.
"""

from __future__ import annotations

import argparse
import collections
import sys
import tempfile
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
POLARITY = {"happy": 1, "surprise": 1, "sad": -1, "anger": -1, "fear": -1, "disgust": -1}
POS_FILES = {"n": "noun", "v": "verb", "a": "adj", "r": "adv"}
SENSES = {"n": 2, "v": 2, "a": 3, "r": 1}  # how many of a seed's senses to follow
RANK = {"seed": 0, "synonym": 1, "derived": 2, "similar": 3, "inflection": 4}


def rank_of(how: str) -> float:
    """Seeds first, then synonyms, derived forms, neighbours by depth, inflections."""
    base, _, depth = how.partition(":")
    return (int(depth) if depth else 0) * 10 + RANK[base]
MAX_DEPTH = 6
TRUSTED_DEPTH = 3  # words further than this from a seed are kept, as weak evidence only
FEELING = {12, 37}  # WordNet lexicographer files noun.feeling and verb.emotion
MAX_SENSES = 8
MAX_FREQUENCY = 8  # sense-tagged occurrences in WordNet's concordance (cntlist.rev)


def read_tsv(path: Path) -> list[list[str]]:
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            rows.append(line.split("\t"))
    return rows


Pointer = tuple[str, int, str, int, int]  # symbol, target offset, target pos, source word, target word


class WordNet:
    """Just enough of WordNet 3.0's data and index files."""

    def __init__(self, root: Path) -> None:
        self.index: dict[tuple[str, str], list[int]] = {}
        self.synsets: dict[tuple[str, int], tuple[list[str], list[Pointer]]] = {}
        self.senses: collections.Counter = collections.Counter()
        self.exceptions: dict[str, list[str]] = collections.defaultdict(list)
        self.lexfile: dict[tuple[str, int], int] = {}
        # Sense-tagged frequency in the Brown-corpus concordance: a proxy for how
        # common (and so how emotionally diluted) a word is.
        self.frequency: collections.Counter = collections.Counter()
        cnt = root / "cntlist.rev"
        if cnt.exists():
            for line in cnt.read_text(encoding="latin-1").splitlines():
                key, _, count = line.split(" ")
                self.frequency[key.split("%")[0]] += int(count)
        for pos, name in POS_FILES.items():
            for line in (root / f"index.{name}").read_text(encoding="latin-1").splitlines():
                if line.startswith(" "):
                    continue
                parts = line.split()
                lemma, n_synsets, n_ptrs = parts[0], int(parts[2]), int(parts[3])
                offsets = [int(x) for x in parts[6 + n_ptrs:6 + n_ptrs + n_synsets]]
                self.index[(lemma, pos)] = offsets
                self.senses[lemma] += n_synsets
            for line in (root / f"data.{name}").read_text(encoding="latin-1").splitlines():
                if line.startswith(" "):
                    continue
                head = line.split(" | ")[0].split()
                offset, lexfile, n_words = int(head[0]), int(head[1]), int(head[3], 16)
                self.lexfile[(pos, offset)] = lexfile
                words = [head[4 + 2 * i].lower() for i in range(n_words)]
                words = [w.split("(")[0] for w in words]  # adjective markers like (p)
                k = 4 + 2 * n_words
                n_ptrs = int(head[k])
                ptrs = []
                for i in range(n_ptrs):
                    sym, target, tpos, st = head[k + 1 + 4 * i: k + 5 + 4 * i]
                    tpos = "a" if tpos == "s" else tpos  # adjective satellites live in data.adj
                    ptrs.append((sym, int(target), tpos, int(st[:2], 16), int(st[2:], 16)))
                self.synsets[(pos, offset)] = (words, ptrs)
            exc = root / f"{name}.exc"
            if exc.exists():
                for line in exc.read_text(encoding="latin-1").splitlines():
                    form, *bases = line.split()
                    for base in bases:
                        self.exceptions[base].append(form)


def inflections(word: str, pos: str, wn: WordNet) -> list[tuple[str, str, int]]:
    """(form, pos, intensity change) for a word's regular and irregular forms."""
    if " " in word or "-" in word or not word.isalpha():
        return []
    out = [(form, pos, 0) for form in wn.exceptions.get(word, [])]
    cons = word[-1] not in "aeiou"
    if pos == "n":
        if word.endswith(("ness", "ity", "ism", "ment", "ance", "ence", "tion")):
            pass  # mostly uncountable: "happinesses" is not a word anyone types
        elif word.endswith(("s", "x", "z", "ch", "sh")):
            out.append((word + "es", "n", 0))
        elif word.endswith("y") and len(word) > 2 and word[-2] not in "aeiou":
            out.append((word[:-1] + "ies", "n", 0))
        else:
            out.append((word + "s", "n", 0))
    elif pos == "v":
        stem_y = word.endswith("y") and word[-2:-1] not in ("a", "e", "i", "o", "u")
        third = word[:-1] + "ies" if stem_y else word + ("es" if word.endswith(("s", "x", "ch", "sh")) else "s")
        out.append((third, "v", 0))
        if word.endswith("e"):
            out += [(word + "d", "v", 0), (word[:-1] + "ing", "v", 0)]
        elif stem_y:
            out += [(word[:-1] + "ied", "v", 0), (word + "ing", "v", 0)]
        elif (len(word) <= 5 and len(word) >= 3 and word[-1] not in "aeiouwxy" and word[-2] in "aeiou"
              and word[-3] not in "aeiou"):
            out += [(word + word[-1] + "ed", "v", 0), (word + word[-1] + "ing", "v", 0)]
        else:
            out += [(word + "ed", "v", 0), (word + "ing", "v", 0)]
    elif pos == "a":
        if word.endswith("y") and cons is False and len(word) > 3:
            pass
        if word.endswith("y") and len(word) > 2:
            out += [(word[:-1] + "ily", "r", 0), (word[:-1] + "iness", "n", 0)]
            if len(word) <= 7:
                out += [(word[:-1] + "ier", "a", 0), (word[:-1] + "iest", "a", 1)]
        elif word.endswith("le") and len(word) > 3:
            out += [(word[:-1] + "y", "r", 0), (word + "ness", "n", 0)]
        elif word.endswith("ic"):
            out.append((word + "ally", "r", 0))
        else:
            out += [(word + "ly", "r", 0), (word + "ness", "n", 0)]
            if len(word) <= 6 and not word.endswith(("ed", "ing", "ful", "ous", "al", "ic", "ive")):
                base = word[:-1] if word.endswith("e") else word
                if len(word) >= 3 and word[-1] not in "aeiouwxy" and word[-2] in "aeiou" and word[-3] not in "aeiou":
                    base = word + word[-1]  # sad -> sadder, saddest
                out += [(base + "er", "a", 0), (base + "est", "a", 1)]
    return out


def vader_lexicon(path: Path | None) -> dict[str, tuple[float, float]]:
    if path is None:
        from vcm_core.wheels import download

        with tempfile.TemporaryDirectory() as tmp, zipfile.ZipFile(download("vaderSentiment==3.3.2", Path(tmp))) as zf:
            text = zf.read("vaderSentiment/vader_lexicon.txt").decode("utf-8")
    else:
        text = path.read_text(encoding="utf-8")
    out = {}
    for line in text.splitlines():
        parts = line.split("\t")
        if len(parts) >= 3:
            out[parts[0]] = (float(parts[1]), float(parts[2]))
    return out


def build(wordnet_root: Path, vader_path: Path | None) -> list[tuple[str, str, str, int, int, str]]:
    wn = WordNet(wordnet_root)
    vader = vader_lexicon(vader_path)
    # word -> category -> (rank, intensity, pos, source)
    found: dict[str, dict[str, tuple[int, int, str, str]]] = collections.defaultdict(dict)

    def add(word: str, pos: str, cat: str, intensity: int, how: str) -> None:
        word = word.replace("_", " ").lower()
        if len(word) < 2:
            return
        intensity = max(1, min(3, intensity))
        prior = found[word].get(cat)
        if prior is None or rank_of(how) < prior[0]:
            found[word][cat] = (rank_of(how), intensity, pos, how)

    seeds = [(r[0], r[1], int(r[2]), r[3], len(r) < 5 or r[4] != "no")
             for r in read_tsv(HERE / "lexicon_sources" / "seeds.tsv")]
    for word, cat, intensity, pos, _ in seeds:
        add(word, pos, cat, intensity, "seed")
    # Breadth-first from each seed's first senses: synonyms, then hyponyms (nouns and
    # verbs), "similar to" and "also see" neighbours (adjectives), derivationally related
    # forms, to depth MAX_DEPTH; intensity drops by one past the first step.
    queue = collections.deque()
    seen: set[tuple[str, int, str]] = set()
    for word, cat, intensity, pos, expand in seeds:
        if expand:
            for offset in wn.index.get((word, pos), [])[: SENSES[pos]]:
                queue.append((pos, offset, cat, intensity, 0))
    while queue:
        pos, offset, cat, intensity, depth = queue.popleft()
        if (pos, offset, cat) in seen or (pos, offset) not in wn.synsets:
            continue
        seen.add((pos, offset, cat))
        words, ptrs = wn.synsets[(pos, offset)]
        for lemma in words:
            add(lemma, pos, cat, intensity, "synonym" if depth == 0 else f"similar:{depth}")
        for sym, target, tpos, _source, dest in ptrs:
            if (tpos, target) not in wn.synsets:
                continue
            if sym == "+" and dest:
                add(wn.synsets[(tpos, target)][0][dest - 1], tpos, cat, intensity,
                    f"derived:{depth}" if depth else "derived")
                if depth < MAX_DEPTH:
                    queue.append((tpos, target, cat, intensity, depth + 1))
            elif depth < MAX_DEPTH and (sym in ("&", "$") or (sym == "~" and wn.lexfile[(tpos, target)] in FEELING)):
                # Hyponyms only inside noun.feeling and verb.emotion keep their emotion
                # ("fear" -> "panic"); elsewhere they drift ("war" -> "covering fire").
                queue.append((tpos, target, cat, intensity - 1 if depth == 0 else intensity, depth + 1))
    # Common words reached only through a seed's neighbours lose their emotion in
    # everyday use ("business", "will", "please"): drop them before inflecting.
    for word in list(found):
        if all(how != "seed" for _, _, _, how in found[word].values()) \
                and wn.frequency.get(word.replace(" ", "_"), 0) >= MAX_FREQUENCY:
            del found[word]
    # Inflections of the lemmas found so far (not of forms made here).
    for word in list(found):
        for cat, (_, intensity, pos, base_how) in list(found[word].items()):
            if (word.replace(" ", "_"), pos) not in wn.index:
                continue
            depth = base_how.partition(":")[2]
            for form, fpos, bump in inflections(word, pos, wn):
                derived_pos = fpos != pos
                if derived_pos and (form, fpos) not in wn.index and form not in vader:
                    continue  # -ly and -ness only where WordNet or VADER knows the word
                add(form, fpos, cat, intensity + bump, f"inflection:{depth}" if depth else "inflection")
    # Words whose everyday sense has no emotion, whatever WordNet relates them to
    # ("spent" money, not spent = exhausted); the team lists them with the reason.
    stop = {r[0] for r in read_tsv(HERE / "lexicon_sources" / "stoplist.tsv")}
    rows = []
    for word, cats in found.items():
        if word in stop and all(c[3] != "seed" for c in cats.values()):
            continue
        cat, (rank, intensity, pos, how) = min(cats.items(), key=lambda kv: (kv[1][0], -kv[1][1], kv[0]))
        senses = wn.senses.get(word.replace(" ", "_"), 0)
        if how != "seed" and senses >= MAX_SENSES:
            continue  # "see", "call", "run": too many senses for a neighbour's emotion to hold
        v = vader.get(word)
        if v is not None and how != "seed":
            mean, sd = v
            if abs(mean) >= 1.0 and (mean > 0) != (POLARITY[cat] > 0) and cat != "surprise":
                continue  # VADER's raters disagree with the category's sign
            intensity = 3 if abs(mean) >= 2.5 else 2 if abs(mean) >= 1.5 else 1
        # Ambiguous: reached from two categories, very polysemous, rated inconsistently
        # by VADER's raters, or only reached through neighbours of a seed's senses.
        # Rival categories: other seeds for a seed; for the rest, categories reached as
        # closely as the trusted depth (a rival five steps out is noise, not ambiguity).
        rivals = sum(1 for c in cats.values() if c[3] == "seed") if how == "seed" else \
            sum(1 for c in cats.values() if c[0] <= rank_of(f"similar:{TRUSTED_DEPTH}"))
        if how == "seed":  # the team chose these: only a rival seed or heavy polysemy makes one ambiguous
            ambiguous = int(rivals > 1 or senses >= 6)
        else:
            ambiguous = int(rivals > 1 or senses >= 4 or (v is not None and v[1] > 1.3) or how.startswith("similar")
                            or rank_of(how) >= 20)
        rows.append((word, pos, cat, intensity, ambiguous, how))
    rows.sort()
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wordnet", type=Path, default=Path("/usr/share/wordnet"))
    parser.add_argument("--vader", type=Path, default=None, help="vader_lexicon.txt (default: pip download)")
    parser.add_argument("--out", type=Path, default=HERE / "src" / "vcm_emotion" / "data" / "lexicon.tsv")
    args = parser.parse_args()
    if not (args.wordnet / "data.noun").exists():
        sys.exit(f"WordNet 3.0 not found in {args.wordnet}: apt-get install wordnet-base")
    rows = build(args.wordnet, args.vader)
    lines = ["# word\tpos\tcategory\tintensity\tambiguous\tsource",
             "# built by plugins/emotion/scripts/build_lexicon.py from the team's seeds, WordNet 3.0 "
             "(Princeton University) and VADER (MIT)"]
    lines += ["\t".join(map(str, r)) for r in rows]
    args.out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"{args.out}: {len(rows)} entries", collections.Counter(r[2] for r in rows))


if __name__ == "__main__":
    main()
