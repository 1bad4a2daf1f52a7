"""The ``emotion.rules`` text analyser: the rule engine behind a component interface."""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

from vcm_core.components import TextAnalyser
from vcm_core.errors import InputError
from vcm_core.params import Param, Schema
from vcm_emotion.analyser import Analyser, Settings
from vcm_emotion.lexicon import Lexicon

#: The shipped domain dictionaries, beside this module.
DOMAINS = Path(__file__).resolve().parent / "domains"


def shipped_domains() -> list[str]:
    return sorted(p.stem for p in DOMAINS.glob("*.yaml"))


def resolve_dictionary(name: str | Path | None) -> Path | None:
    """A shipped domain by name (``stock_market``) or a path to a YAML/CSV dictionary."""
    if name is None:
        return None
    text = str(name)
    if text in shipped_domains():
        return DOMAINS / f"{text}.yaml"
    path = Path(text)
    if not path.exists():
        raise InputError(f"{path}: dictionary not found (shipped domains: {', '.join(shipped_domains())})")
    return path


def make_analyser(perspective: str = "speaker", threshold: float = 1.0, dictionary: str | Path | None = None,
                  **extra: Any) -> Analyser:
    lexicon = Lexicon.base()
    path = resolve_dictionary(dictionary)
    if path is not None:
        lexicon = lexicon.layered(path)
    return Analyser(lexicon, Settings(perspective=perspective, threshold=threshold, **extra))


class RulesAnalyser(TextAnalyser):
    """Emotions, intensity and mood from text by explainable rules, as the paper's engine does."""

    name = "emotion.rules"
    params: ClassVar[Schema] = Schema(
        perspective=Param("choice", "speaker", "speaker: only first-person, present-tense emotions count "
                          "(chat); any: every clause counts (articles, headlines)", choices=("speaker", "any")),
        threshold=Param("float", 1.0, "least score a sentence needs to carry an emotion", min=0.1, max=9.0),
        dictionary=Param("str", None, "a domain dictionary layered on the lexicon: a shipped name "
                         "(stock_market) or a YAML/CSV path"),
    )

    def _analyser(self) -> Analyser:
        if not hasattr(self, "_engine"):
            self._engine = make_analyser(self.options["perspective"], self.options["threshold"],
                                         self.options["dictionary"])
        return self._engine

    def analyse(self, text: str, speaker: str = "user") -> dict[str, Any]:
        return self._analyser().analyse(text, speaker)
