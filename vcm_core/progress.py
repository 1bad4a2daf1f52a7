"""Progress display: a bar on a terminal, a few plain lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Progress of one task; ``advance`` it, then ``close`` it (or use ``with``)."""

    def __init__(self, label: str, total: int, stream: TextIO | None = None,
                 tty: bool | None = None) -> None:
        self.label = label
        self.total = max(int(total), 0)
        self.done = 0
        self.stream = stream if stream is not None else sys.stderr
        self.tty = self.stream.isatty() if tty is None else tty
        self._last_draw = 0.0
        self._last_quarter = -1
        self._start = time.perf_counter()
        self._draw(force=True)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def advance(self, n: int = 1) -> None:
        self.done = min(self.done + n, self.total) if self.total else self.done + n
        self._draw()

    def close(self) -> None:
        if self.total:
            self.done = self.total
        self._draw(force=True, final=True)

    def _draw(self, force: bool = False, final: bool = False) -> None:
        frac = self.done / self.total if self.total else (1.0 if final else 0.0)
        if self.tty:
            now = time.perf_counter()
            if not force and now - self._last_draw < 0.1:
                return
            self._last_draw = now
            width = 30
            fill = int(round(frac * width))
            bar = "#" * fill + "-" * (width - fill)
            self.stream.write(f"\r  {self.label:<28} [{bar}] {frac:6.1%} {self.done}/{self.total}")
            if final:
                self.stream.write(f"  {time.perf_counter() - self._start:.2f}s\n")
            self.stream.flush()
            return
        # Plain lines: one at each quarter, so logs stay short.
        quarter = int(frac * 4) if not final else 4
        if quarter != self._last_quarter and (force or quarter > self._last_quarter):
            self._last_quarter = quarter
            self.stream.write(f"  {self.label}: {self.done}/{self.total} ({frac:.0%})\n")
            self.stream.flush()
