"""The ``emotion.rules`` text analyser: the rule engine behind a component interface."""

from __future__ import annotations

from typing import Any, ClassVar

from vcm_core.components import TextAnalyser
from vcm_core.params import Param, Schema
from vcm_emotion.analyser import Analyser
from vcm_emotion.dictionaries import make_analyser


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
