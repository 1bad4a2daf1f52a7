"""Core tests: small in-test plugins that exercise every hook family."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
