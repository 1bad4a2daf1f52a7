"""The shipped domain dictionaries, and an analyser made with the base lexicon and one of them.

Apart from the component (``component.py``), so that ``vcm emotion analyse`` starts
without the core's component and parameter machinery.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from vcm_core.errors import InputError
from vcm_core.filenames import name_problem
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
    unnamable = name_problem(text)
    if unnamable:
        raise InputError(f"dictionary: {unnamable}")
    path = Path(text)
    if not path.exists():
        raise InputError(f"{path}: dictionary not found (shipped domains: {', '.join(shipped_domains())})")
    return path


def make_analyser(perspective: str = "speaker", threshold: float = 1.0, dictionary: str | Path | None = None,
                  **extra: Any) -> Analyser:
    """An analyser over the base lexicon, with ``dictionary`` (a shipped name or a path) layered on."""
    lexicon = Lexicon.base()
    path = resolve_dictionary(dictionary)
    if path is not None:
        lexicon = lexicon.layered(path)
    return Analyser(lexicon, Settings(perspective=perspective, threshold=threshold, **extra))
