"""Fixtures: the tiny test world (built once), and chat servers run as real processes
(``vcm chat serve``) on free loopback ports, with Redis where a test asks for it."""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from chat_helpers import TINY, Server, free_port  # noqa: E402


@pytest.fixture(scope="session")
def chat_work(tmp_path_factory) -> Path:
    """A work folder with the tiny world built (and a head of the default look)."""
    from vcm_chat.cli import build_world

    work = tmp_path_factory.mktemp("chat-work")
    build_world(TINY, work, rebuild=True, stream=open(os.devnull, "w"))
    return work


@pytest.fixture
def server(chat_work, tmp_path):
    """A running server on the tiny world, with a history of its own."""
    s = Server(chat_work, tmp_path / "chat.sqlite").start()
    yield s
    s.stop()


@pytest.fixture
def redis_url(tmp_path):
    """A Redis server of the test's own (Debian's redis-server), on a free port."""
    binary = shutil.which("redis-server")
    if binary is None:
        pytest.skip("redis-server is not installed (Debian: apt install redis-server)")
    port = free_port()
    proc = subprocess.Popen([binary, "--port", str(port), "--save", "", "--appendonly", "no", "--dir", str(tmp_path)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        with contextlib.suppress(OSError), socket.create_connection(("127.0.0.1", port), timeout=0.5):
            break
        time.sleep(0.05)
    yield f"redis://127.0.0.1:{port}/0", proc
    if proc.poll() is None:
        proc.kill()
        proc.wait(5)
