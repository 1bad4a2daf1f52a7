"""The chat tests' helpers: free ports and ``vcm chat serve`` processes."""

from __future__ import annotations

import contextlib
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

HERE = Path(__file__).resolve().parent
TINY = HERE / "data" / "tiny.yaml"
VCM = Path(sys.executable).with_name("vcm")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """A ``vcm chat serve`` process; ``restart()`` kills it and starts it again on the
    same port, history and work folder."""

    def __init__(self, work: Path, db: Path, redis: str | None = None, recipe: Path = TINY) -> None:
        self.work, self.db, self.redis, self.recipe = work, db, redis, recipe
        self.port = free_port()
        self.proc: subprocess.Popen | None = None
        self.log = work / f"server-{self.port}.log"

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def ws(self) -> str:
        return f"ws://127.0.0.1:{self.port}/ws"

    def start(self) -> Server:
        argv = [str(VCM), "chat", "serve", str(self.recipe), "--port", str(self.port), "--work", str(self.work),
                "--db", str(self.db)]
        if self.redis:
            argv += ["--redis", self.redis]
        self._out = self.log.open("a")
        self.proc = subprocess.Popen(argv, stdout=self._out, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the server exited ({self.proc.returncode}):\n{self.log.read_text()}")
            with contextlib.suppress(OSError):
                fetch(f"{self.url}/rooms")
                return self
            time.sleep(0.1)
        raise RuntimeError(f"the server did not start:\n{self.log.read_text()}")

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait(10)
        self.proc = None

    def restart(self) -> Server:
        self.kill()
        return self.start()

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()
        self.proc = None

    def output(self) -> str:
        return self.log.read_text()


def fetch(url: str) -> bytes:
    """The body of a GET of a loopback ``http://`` URL."""
    assert url.startswith("http://127.0.0.1:")
    return urllib.request.urlopen(url, timeout=10).read()  # noqa: S310 - a loopback http URL, checked above
