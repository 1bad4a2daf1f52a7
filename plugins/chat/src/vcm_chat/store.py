"""Chat history in SQLite: every message frame of every room, by sequence number.

SQLite is embedded (no set-up) and, in WAL mode, shared by several server processes on
one machine (the Redis set-up): each process writes the messages it accepted, and any
process reads them all back for a joining or reconnecting client.
"""

from __future__ import annotations

import json
import sqlite3
import threading
from pathlib import Path
from typing import Any

from vcm_core.errors import InputError
from vcm_core.filenames import special_kind

SCHEMA = """
CREATE TABLE IF NOT EXISTS messages (
    room TEXT NOT NULL,
    seq INTEGER NOT NULL,
    audience TEXT,            -- JSON list of the names that heard it; NULL: the whole room
    frame TEXT NOT NULL,      -- the message frame as clients got it
    PRIMARY KEY (room, seq)
);
"""


class History:
    """The messages of every room, in one SQLite file (``:memory:`` for none kept)."""

    def __init__(self, path: Path | str) -> None:
        self.path = str(path)
        self._lock = threading.Lock()
        kind = special_kind(self.path) if self.path != ":memory:" else None
        if kind is not None:  # SQLite would try, and leave its journal beside it (/dev/zero-journal)
            raise InputError(f"{self.path}: cannot keep the chat history there: a {kind}, not a file")
        try:
            self._db = sqlite3.connect(self.path, check_same_thread=False, timeout=10.0, isolation_level=None)
            if self.path != ":memory:":
                self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA busy_timeout=10000")
            self._db.executescript(SCHEMA)
        except sqlite3.Error as exc:  # a folder, a file of another kind, no permission
            raise InputError(f"{self.path}: cannot keep the chat history there: {exc}") from None

    def last_seq(self, room: str) -> int:
        with self._lock:
            row = self._db.execute("SELECT MAX(seq) FROM messages WHERE room = ?", (room,)).fetchone()
        return int(row[0] or 0)

    def add(self, room: str, seq: int, frame: dict[str, Any], audience: list[str] | None) -> None:
        with self._lock:
            self._db.execute("INSERT INTO messages (room, seq, audience, frame) VALUES (?, ?, ?, ?)",
                             (room, seq, None if audience is None else json.dumps(sorted(audience)),
                              json.dumps(frame, separators=(",", ":"))))

    def since(self, room: str, seq: int, member: str, limit: int | None = None) -> list[dict[str, Any]]:
        """The messages after ``seq`` that ``member`` heard (or may read: the whole room's),
        oldest first; with ``limit``, only the latest that many."""
        # The audience is a JSON list of names, each written as json.dumps writes it, so
        # the member is in it where that spelling of the name is.
        query = ("SELECT frame FROM messages WHERE room = ? AND seq > ? AND (audience IS NULL OR "
                 "instr(audience, ?) > 0) ORDER BY seq DESC")
        args: tuple[Any, ...] = (room, seq, json.dumps(member))
        if limit:
            query, args = query + " LIMIT ?", (*args, limit)
        with self._lock:
            rows = self._db.execute(query, args).fetchall()
        return [json.loads(frame) for (frame,) in reversed(rows)]

    def close(self) -> None:
        with self._lock:
            self._db.close()
