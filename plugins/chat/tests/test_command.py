"""``vcm chat serve``: what cannot serve is a clear error before the world is built."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from vcm_chat.store import History
from vcm_core.errors import InputError

RECIPE = Path(__file__).resolve().parents[3] / "recipes" / "chat.yaml"


def serve(*args):
    return subprocess.run([sys.executable, "-m", "vcm_core.cli", "chat", "serve", str(RECIPE), *args],
                          capture_output=True, text=True, timeout=120, check=False)


def test_a_port_already_taken_is_named():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = serve("--port", str(port))
    assert done.returncode == 1 and f"cannot listen on 127.0.0.1:{port}" in done.stderr
    assert "building the world" not in done.stderr and "Traceback" not in done.stderr


def test_a_history_that_is_not_a_database_is_named(tmp_path):
    (tmp_path / "notes.txt").write_text("not SQLite " * 100)
    done = serve("--db", str(tmp_path / "notes.txt"))
    assert done.returncode == 1 and "notes.txt: cannot keep the chat history there: file is not a database" \
        in done.stderr
    assert "building the world" not in done.stderr and "Traceback" not in done.stderr


def test_a_history_in_a_folder_that_is_a_file(tmp_path):
    (tmp_path / "f").write_text("")
    with pytest.raises(InputError, match="cannot keep the chat history there"):
        History(tmp_path / "f" / "chat.sqlite")


def test_a_history_that_is_a_pipe_is_refused_before_sqlite_writes_beside_it(tmp_path):
    # --db /dev/zero made SQLite write /dev/zero-journal into /dev.
    os.mkfifo(tmp_path / "pipe")
    with pytest.raises(InputError, match="pipe: cannot keep the chat history there: a named pipe, not a file"):
        History(tmp_path / "pipe")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_a_kept_world_whose_rooms_cannot_be_read_is_built_again(chat_work, tmp_path):
    import io
    import shutil

    from chat_helpers import TINY

    from vcm_chat.cli import build_world

    work = tmp_path / "work"
    shutil.copytree(chat_work, work)
    _, _, rooms = build_world(TINY, work, rebuild=False, stream=io.StringIO())
    (work / "rooms.json").write_text('[{"name": "lobby"')  # cut short
    said = io.StringIO()
    _, _, again = build_world(TINY, work, rebuild=False, stream=said)
    assert "building the world" in said.getvalue() and again == rooms
    kept = io.StringIO()
    assert build_world(TINY, work, rebuild=False, stream=kept)[2] == rooms and not kept.getvalue()


@pytest.mark.parametrize("url,message", [("notaurl", "Redis URL must specify one of the following schemes"),
                                         ("redis://127.0.0.1:{port}/0", "no Redis answers there")])
def test_a_redis_that_cannot_serve_is_named_before_the_build(url, message):
    with socket.socket() as closed:  # a port with no server behind it
        closed.bind(("127.0.0.1", 0))
        port = closed.getsockname()[1]
    done = serve("--redis", url.format(port=port))
    assert done.returncode == 1 and "--redis" in done.stderr and message in done.stderr
    assert "building the world" not in done.stderr and "Traceback" not in done.stderr


def test_a_work_folder_that_is_a_file_is_named(tmp_path):
    (tmp_path / "notes.txt").write_text("")
    done = serve("--work", str(tmp_path / "notes.txt"))
    assert done.returncode == 1 and "--work" in done.stderr and "notes.txt is a file, not a folder" in done.stderr
    assert "Traceback" not in done.stderr
