"""The one way tests reach third-party data in ``../shared/data`` beside the checkout."""

from __future__ import annotations

import os
from pathlib import Path

import pytest


def shared_data_dir() -> Path | None:
    """``$VCM_SHARED_DATA``, else the first ``shared/data`` found beside a parent folder."""
    env = os.environ.get("VCM_SHARED_DATA")
    if env:
        return Path(env) if Path(env).is_dir() else None
    for start in (Path.cwd(), Path(__file__).resolve()):
        for parent in (start, *start.parents):
            candidate = parent.parent / "shared" / "data"
            if candidate.is_dir():
                return candidate
    return None


def shared_file(relative: str) -> Path:
    """The path of ``shared/data/<relative>``; skips the calling test when it is absent."""
    base = shared_data_dir()
    if base is None:
        pytest.skip("third-party test data ../shared/data is not present beside this checkout "
                    "(set VCM_SHARED_DATA to point at it)")
    path = base / relative
    if not path.exists():
        pytest.skip(f"shared test data {relative} is missing from {base}")
    return path
