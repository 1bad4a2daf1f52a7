"""The component, the CLI (text, --json, --jsonl), domain dictionaries and document mode."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from vcm_core.errors import InputError
from vcm_core.testing import CommandContract, TextAnalyserContract
from vcm_emotion.dictionaries import make_analyser


class TestRulesAnalyser(TextAnalyserContract):
    component = "emotion.rules"

    def sample_texts(self):
        return [*super().sample_texts(), "", "!!!", "Mr. Smith is 3.5 m tall. I hate you :-)"]


class TestEmotionCommand(CommandContract):
    command = "emotion"


def vcm(*args, stdin=None):
    return subprocess.run([sys.executable, "-m", "vcm_core.cli", "emotion", *args], input=stdin,
                          capture_output=True, text=True, timeout=120, check=False)


def test_cli_human_readable():
    done = vcm("analyse", "I am so happy to see you!")
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("happy (intensity 3)") and "happy=happy/intensifier+1" in done.stdout


def test_cli_json():
    result = json.loads(vcm("analyse", "--json", "I am furious!").stdout)
    assert result["emotion"] == "anger" and result["sentences"][0]["words"][0]["word"] == "furious"


def test_cli_jsonl_keeps_mood_unless_independent():
    lines = "I am so sad.\nI am miserable.\nHello there.\n"
    out = [json.loads(x) for x in vcm("analyse", "--jsonl", stdin=lines).stdout.splitlines()]
    assert [o["emotion"] for o in out] == ["sad", "sad", None]
    assert out[2]["mood"]["emotion"] == "sad"
    for o in out:
        assert {"text", "emotion", "intensity", "sentences", "mood"} <= set(o)
        assert 0 <= o["intensity"] <= 3
    independent = [json.loads(x) for x in vcm("analyse", "--jsonl", "--independent", stdin=lines).stdout.splitlines()]
    assert independent[2]["mood"]["emotion"] is None


def test_cli_jsonl_writes_unicode_and_survives_undecodable_bytes():
    import os

    lines = "Je suis très heureux 😀\nI am happy\n".encode() + b"\xff\xfe broken \xc3 and sad\nok\n"
    done = subprocess.run([sys.executable, "-m", "vcm_core.cli", "emotion", "analyse", "--jsonl"], input=lines,
                          capture_output=True, timeout=120, check=False, env={**os.environ, "LC_ALL": "C"})
    assert done.returncode == 0, done.stderr
    out = [json.loads(x) for x in done.stdout.decode("utf-8").splitlines()]
    assert len(out) == 4 and out[0]["text"] == "Je suis très heureux 😀"
    assert out[1]["emotion"] == "happy" and out[2]["emotion"] == "sad" and out[3]["emotion"] is None


def test_stock_market_domain():
    plain = make_analyser(perspective="any")
    market = make_analyser(perspective="any", dictionary="stock_market")
    text = "Shares plunged after the report."
    assert plain.analyse(text)["emotion"] is None
    assert market.analyse(text)["emotion"] == "fear"
    assert market.analyse("Tesla stock soared to a record high!")["emotion"] == "happy"
    assert market.analyse("The bear market continues.")["emotion"] is None


def test_custom_csv_dictionary_and_its_errors(tmp_path):
    path = tmp_path / "d.csv"
    path.write_text("word,category,intensity\nbrexit,fear,2\n")
    assert make_analyser(dictionary=path).analyse("Brexit.")["emotion"] == "fear"
    path.write_text("word,category,intensity\nbrexit,worry,2\n")
    with pytest.raises(InputError, match=r"d\.csv:2: category must be one of"):
        make_analyser(dictionary=path)
    with pytest.raises(InputError, match="dictionary not found"):
        make_analyser(dictionary=tmp_path / "none.yaml")
    path.write_bytes(b'word,category\r\n"brexit",fear\r\n')  # Windows line ends, a quoted word
    assert make_analyser(dictionary=path).analyse("Brexit.")["emotion"] == "fear"
    path.write_text('word,category\n"brexit\nday",fear\noops,worry\n')  # a quoted field over two lines
    with pytest.raises(InputError, match=r"d\.csv:4: category must be one of"):
        make_analyser(dictionary=path)


@pytest.mark.parametrize("name,content,message", [
    ("latin1.csv", "caf\xe9,happy\n".encode("latin-1"), r"latin1\.csv: not UTF-8 text \(byte 3"),
    ("binary.yaml", b"\xff\xfe\x00words", r"binary\.yaml: not UTF-8 text"),
    ("number.yaml", b"words: {brexit: 3}\n", r"number\.yaml: 'brexit': expected a category"),
    ("folder.yaml", None, r"folder\.yaml: cannot read"),
])
def test_unreadable_dictionaries_are_errors_naming_the_file(tmp_path, name, content, message):
    path = tmp_path / name
    if content is None:
        path.mkdir()
    else:
        path.write_bytes(content)
    with pytest.raises(InputError, match=message):
        make_analyser(dictionary=path)


def test_a_dictionary_name_no_file_can_have_is_an_error(tmp_path):
    with pytest.raises(InputError, match=r"dictionary: x{40}\.\.\. is a name of 305 bytes"):
        make_analyser(dictionary=tmp_path / ("x" * 300 + ".yaml"))


def test_a_dictionary_that_never_ends_is_refused_not_read_into_memory(tmp_path):
    (tmp_path / "zero.yaml").symlink_to("/dev/zero")
    with pytest.raises(InputError, match=r"zero\.yaml: more than 64 MiB, not a dictionary"):
        make_analyser(dictionary=tmp_path / "zero.yaml")


def test_document_mode_distribution():
    a = make_analyser(perspective="any")
    doc = a.analyse_document("The team won. Fans were thrilled! Then the stadium collapsed. People were terrified.")
    assert len(doc["sentences"]) == 4
    dist = doc["distribution"]
    assert abs(sum(dist.values()) - 1.0) < 1e-6 and dist["happy"] >= 0.25 and dist["fear"] >= 0.25


def test_lexicon_has_categories_intensities_and_ambiguity():
    from vcm_emotion.lexicon import CATEGORIES, Lexicon

    lex = Lexicon.base()
    assert len(lex) >= 21_000  # the paper's size
    assert len(lex.words) > 20_000 and len(lex.phrases) > 100 and len(lex.emoticons) > 40
    assert {e.category for e in lex.words.values() if e.source != "phrase"} == set(CATEGORIES)
    assert {e.intensity for e in lex.words.values() if e.source != "phrase"} == {1, 2, 3}
    assert any(e.ambiguous for e in lex.words.values()) and not all(e.ambiguous for e in lex.words.values())
    assert lex.words["furious"].category == "anger" and lex.words["terrified"].intensity == 3


def test_the_words_are_made_from_their_lines_when_asked_for():
    """The base lexicon keeps its words as lexicon.tsv lines until they are looked up; as
    a mapping it is the table itself, and a layered copy sees the same entries."""
    from vcm_emotion.lexicon import DATA, Entry, Lexicon

    lex = Lexicon.base()
    rows = {}
    for line in (Path(DATA) / "lexicon.tsv").read_text(encoding="utf-8").splitlines():
        if line and not line.startswith("#"):
            word, pos, category, intensity, ambiguous, source = line.split("\t")
            if " " not in word:  # multi-word lemmas are phrases
                rows[word] = Entry(word, category, int(intensity), ambiguous == "1", pos, source)
    words = lex.words
    assert set(rows) <= set(words) and len(words) == len(list(words))
    for word, entry in rows.items():
        if words[word].source != "phrase":  # the team's one-word idioms take precedence
            assert words[word] == entry and words.get(word) is words[word]
    assert words.get("no-such-word-here") is None and "no-such-word-here" not in words
    with pytest.raises(KeyError):
        words["no-such-word-here"]
    assert words["goodbye"].source == "phrase"


def test_cli_stops_quietly_when_the_reader_goes_away(tmp_path):
    """``vcm emotion analyse --jsonl < chat.txt | head -1``: no BrokenPipeError traceback."""
    chat = tmp_path / "chat.txt"
    chat.write_text("I am so happy to see you. I hate waiting.\n" * 20_000)
    with chat.open("rb") as stdin:
        proc = subprocess.Popen([sys.executable, "-m", "vcm_core.cli", "emotion", "analyse", "--jsonl"],
                                stdin=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    assert json.loads(proc.stdout.readline())["emotion"]
    proc.stdout.close()  # as head does after its line
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141  # 128 + SIGPIPE, as a Unix tool killed by the signal reports
    assert "Traceback" not in err and "BrokenPipeError" not in err


def test_cli_text_mode_escapes_terminal_control_bytes():
    done = vcm("analyse", "I am so \x1b[2Jhappy\x07 today!")
    assert done.returncode == 0
    assert "\x1b" not in done.stdout and "\x07" not in done.stdout
    assert "I am so \\x1b[2Jhappy\\x07 today!" in done.stdout


def test_cli_jsonl_answers_a_line_before_the_input_ends():
    """A chat client writes a line and waits for its answer with the pipe still open."""
    import selectors

    proc = subprocess.Popen([sys.executable, "-m", "vcm_core.cli", "emotion", "analyse", "--jsonl"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdin is not None and proc.stdout is not None
    try:
        answers = []
        with selectors.DefaultSelector() as selector:
            selector.register(proc.stdout, selectors.EVENT_READ)
            for line in (b"I am so happy!\n", b"I am furious.\n"):
                proc.stdin.write(line)
                proc.stdin.flush()
                assert selector.select(timeout=60), "no answer while the input stays open"
                answers.append(json.loads(proc.stdout.readline()))
        assert [a["emotion"] for a in answers] == ["happy", "anger"]
    finally:
        proc.stdin.close()
        proc.wait(timeout=60)
    assert proc.returncode == 0, proc.stderr.read() if proc.stderr else ""


def test_jsonl_splits_lines_as_text_mode_does(monkeypatch):
    """Read a few bytes at a time, line ends (\\n, \\r\\n, \\r), characters of several bytes and
    a last line without its newline come out as ``for line in sys.stdin`` reads them."""
    import io

    from vcm_emotion import cli

    raw = "I am happy\r\nso sad\rété furieux 😀\n\nlast one".encode()
    for block in (1, 2, 3, 5, 64):
        monkeypatch.setattr(cli, "READ_BLOCK", block)
        out = io.BytesIO()
        monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(raw), encoding="utf-8"))
        monkeypatch.setattr(sys, "stdout", io.TextIOWrapper(out, encoding="utf-8"))
        cli._jsonl(make_analyser(), "user", independent=True)
        texts = [json.loads(x)["text"] for x in out.getvalue().decode().splitlines()]
        assert texts == ["I am happy", "so sad", "été furieux 😀", "", "last one"], block


@pytest.mark.parametrize("args,closed,message", [
    (["analyse", "--jsonl"], "<&-", "stdin is closed"),
    (["analyse"], "<&-", "stdin is closed"),
    (["analyse", "--jsonl"], ">&-", "stdout is closed"),
])
def test_cli_says_which_stream_is_closed(args, closed, message):
    import shlex

    command = " ".join(shlex.quote(a) for a in [sys.executable, "-m", "vcm_core.cli", "emotion", *args])
    done = subprocess.run(["bash", "-c", f"{command} {closed}"], input="I am happy\n", capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 1 and message in done.stderr and "Traceback" not in done.stderr


@pytest.mark.parametrize("mode", ["--jsonl", "--json", None])
def test_undecodable_input_is_analysed_in_any_locale(mode):
    """Python reads stdin strictly in most locales (here forced by PYTHONIOENCODING): bytes
    that are not UTF-8 are kept as lone surrogates all the same, and the JSON stays UTF-8."""
    import os

    args = [sys.executable, "-m", "vcm_core.cli", "emotion", "analyse", *([mode] if mode else [])]
    done = subprocess.run(args, input=b"so \xff sad\r\n", capture_output=True, timeout=120, check=False,
                          env={**os.environ, "PYTHONIOENCODING": "utf-8:strict"})
    assert done.returncode == 0 and b"Traceback" not in done.stderr, done.stderr
    out = done.stdout.decode("utf-8")  # valid UTF-8 whatever came in
    if mode:
        result = json.loads(out.splitlines()[0] if mode == "--jsonl" else out)
        assert result["text"].startswith("so \udcff sad") and result["emotion"] == "sad"
    else:
        assert out.startswith("sad") and "\\udcff" in out


def test_stdin_replaced_by_a_text_stream_is_read(monkeypatch, capsys):
    import io

    from vcm_core.cli import main

    monkeypatch.setattr(sys, "stdin", io.StringIO("I am furious!"))
    assert main(["emotion", "analyse", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["emotion"] == "anger"
