"""Load on the chat server: many WebSocket users in many rooms, loopback only.

    .venv/bin/python benchmarks/chat_load.py [--users 1000] [--room-size 10] [--rate 100] [--seconds 20]

Starts ``vcm chat serve`` on a generated world of rooms (tables of ``--room-size``
seats), joins ``--users`` users from this process, then sends ``--rate`` messages a
second from random users for ``--seconds``. Reports messages/s, fan-out latency (send to
receipt, every receiver) p50/p99, whether every receiver got every message it should
exactly once (by sequence number), and the server's memory per connection: for one
process, and for two processes sharing the rooms through Redis (Debian's redis-server,
started here), users split between them.

The peer, in the same run, is a bare aiohttp WebSocket broadcast server (``--peer``
runs it): the same joins and the same fan-out, without analysis, keyframes, history
or checks. The ratio says what the chat's work costs on top of the transport. The
analysis-to-animation path (Emotion Analyser plus keyframer) is timed per message in
this process too: the goal is a p99 under 10 ms.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import random
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import aiohttp

VCM = Path(sys.executable).with_name("vcm")
SENTENCES = [
    "I am so happy to see you!", "Are you coming to the market later?", "I really hate waiting for the tram.",
    "That is wonderful news, congratulations!", "I'm scared of the dark streets at night.",
    "The coffee here is disgusting.", "Wow, I did not expect that at all!", "I feel a bit sad today.",
    "Let's meet by the station at six.", "I'm not angry, just tired.", "If it rains, we stay inside.",
    "Thank you so much, that was lovely.",
]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def world_recipe(folder: Path, rooms: int, seats: int) -> Path:
    side = max(1, int(rooms ** 0.5 + 0.999))
    lines = ["vcm: 1", "scene: {name: chat-load, location: {lat: 60.17, lon: 24.94}}", "steps:",
             "  - use: chat.rooms", "    with:", "      rooms:"]
    for k in range(rooms):
        lines.append(f"        - {{name: r{k}, position: [{(k % side) * 10}, {(k // side) * 10}], seats: {seats}}}")
    lines.append("outputs: []")
    path = folder / "load.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def start(argv: list[str], port: int, log: Path) -> subprocess.Popen:
    """Start a server process and wait until it listens on ``port``."""
    proc = subprocess.Popen(argv, stdout=log.open("w"), stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise SystemExit(f"the server exited:\n{log.read_text()}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.5):
                return proc
        except OSError:
            time.sleep(0.2)
    raise SystemExit("the server did not start")


class Load:
    """The users' side: joins, sends, and what every receiver got."""

    def __init__(self, urls: list[str], users: int, room_size: int) -> None:
        self.urls, self.users, self.room_size = urls, users, room_size
        self.sockets: list[aiohttp.ClientWebSocketResponse] = []
        self.rooms: list[str] = []
        self.sent: dict[str, tuple[float, str]] = {}  # id -> (time, room)
        self.got: dict[str, list[int]] = {}  # id -> receivers' indices
        self.latency: list[float] = []
        self.seqs: dict[int, list[int]] = {}  # receiver -> sequence numbers (per room, one room each)

    async def warm_up(self, session: aiohttp.ClientSession) -> None:
        """One user per server joins and speaks first, so that the head and the pronouncing
        dictionary are loaded before anything is timed (they load once per process)."""
        for k, url in enumerate(self.urls):
            async with session.ws_connect(url) as ws:
                await ws.send_str(json.dumps({"type": "join", "v": 1, "room": "r0", "name": f"warm{k}"}))
                await ws.receive()
                await ws.send_str(json.dumps({"type": "say", "text": "Hello there, warming up!", "id": f"w{k}"}))
                while json.loads((await ws.receive()).data).get("type") != "message":
                    pass

    async def join_all(self, session: aiohttp.ClientSession) -> float:
        t0 = time.perf_counter()
        for k in range(self.users):
            room = f"r{k // self.room_size}"
            ws = await session.ws_connect(self.urls[k % len(self.urls)], max_msg_size=0, heartbeat=None)
            await ws.send_str(json.dumps({"type": "join", "v": 1, "room": room, "name": f"u{k}"}))
            first = json.loads((await ws.receive()).data)
            if first.get("type") != "welcome":
                raise SystemExit(f"u{k} was refused: {first}")
            self.sockets.append(ws)
            self.rooms.append(room)
            self.seqs[k] = []
        return time.perf_counter() - t0

    async def read(self, k: int) -> None:
        ws = self.sockets[k]
        async for msg in ws:
            frame = json.loads(msg.data)
            if frame.get("type") != "message":
                continue
            now = time.perf_counter()
            ident = frame["id"]
            sent = self.sent.get(ident)
            if sent is not None:
                self.latency.append(now - sent[0])
                self.got.setdefault(ident, []).append(k)
            self.seqs[k].append(frame["seq"])

    async def send(self, rate: float, seconds: float) -> float:
        rng = random.Random(7)
        n = int(rate * seconds)
        t0 = time.perf_counter()
        speakers = [0] * self.users  # spread so that nobody passes the rate limit
        for i in range(n):
            due = t0 + i / rate
            delay = due - time.perf_counter()
            if delay > 0:
                await asyncio.sleep(delay)
            k = rng.randrange(self.users)
            while speakers[k] > i / rate * 1.5 + 4:
                k = rng.randrange(self.users)
            speakers[k] += 1
            ident = f"m{i}"
            self.sent[ident] = (time.perf_counter(), self.rooms[k])
            await self.sockets[k].send_str(json.dumps({"type": "say", "text": rng.choice(SENTENCES), "id": ident}))
        return time.perf_counter() - t0

    def check(self) -> tuple[int, int, int]:
        """(deliveries expected, deliveries made, receivers that saw a sequence number twice)."""
        members: dict[str, int] = {}
        for room in self.rooms:
            members[room] = members.get(room, 0) + 1
        expected = sum(members[room] for _, room in self.sent.values())
        made = sum(len(v) for v in self.got.values())
        twice = sum(1 for seqs in self.seqs.values() if len(seqs) != len(set(seqs)))
        return expected, made, twice


async def run_load(urls: list[str], users: int, room_size: int, rate: float, seconds: float,
                   pids: list[int]) -> dict:
    # (no limit on connections: aiohttp's default of 100 would hold the 101st join back)
    async with aiohttp.ClientSession(connector=aiohttp.TCPConnector(limit=0)) as session:
        load = Load(urls, users, room_size)
        await load.warm_up(session)
        before = sum(rss_mb(p) for p in pids)
        join_s = await load.join_all(session)
        after = sum(rss_mb(p) for p in pids)
        readers = [asyncio.create_task(load.read(k)) for k in range(users)]
        sent_s = await load.send(rate, seconds)
        await asyncio.sleep(3.0)  # the last deliveries
        for ws in load.sockets:
            await ws.close()
        for r in readers:
            r.cancel()
        expected, made, twice = load.check()
        lat = sorted(load.latency)
        return {"join_s": join_s, "mb_per_conn": (after - before) / users, "rate": len(load.sent) / sent_s,
                "expected": expected, "made": made, "twice": twice,
                "p50_ms": 1000 * lat[len(lat) // 2] if lat else float("nan"),
                "p99_ms": 1000 * lat[int(len(lat) * 0.99)] if lat else float("nan")}


def report(label: str, r: dict) -> None:
    print(f"{label:38s} {r['rate']:6.1f} msg/s sent, fan-out p50 {r['p50_ms']:6.1f} ms, p99 {r['p99_ms']:6.1f} ms, "
          f"delivered {r['made']:,}/{r['expected']:,}, repeated seq: {r['twice']}, "
          f"{r['mb_per_conn'] * 1024:5.1f} KiB/connection, joins {r['join_s']:.1f} s")


def peer_server(port: int) -> None:
    """The peer: joins and broadcast to the room, nothing else."""
    from aiohttp import web

    rooms: dict[str, set] = {}
    seq: dict[str, int] = {}

    async def socket_(request):
        ws = web.WebSocketResponse(heartbeat=None)
        await ws.prepare(request)
        room = None
        async for msg in ws:
            frame = json.loads(msg.data)
            if frame["type"] == "join":
                room = frame["room"]
                rooms.setdefault(room, set()).add(ws)
                await ws.send_str(json.dumps({"type": "welcome"}))
            elif frame["type"] == "say" and room is not None:
                seq[room] = seq.get(room, 0) + 1
                data = json.dumps({"type": "message", "seq": seq[room], "id": frame["id"], "text": frame["text"]})
                for other in list(rooms[room]):
                    await other.send_str(data)
        if room is not None:
            rooms[room].discard(ws)
        return ws

    app = web.Application()
    app.router.add_get("/ws", socket_)
    web.run_app(app, host="127.0.0.1", port=port, print=None)


def analysis_path(count: int = 2000) -> tuple[float, float]:
    """p50 and p99 (ms) of the Emotion Analyser plus keyframer per message, warm."""
    from vcm_chat.speech import Voices

    voices = Voices()
    for s in SENTENCES:
        voices.speak("warm/up", s, 1)
    times = []
    rng = random.Random(3)
    for i in range(count):
        text = rng.choice(SENTENCES)
        t0 = time.perf_counter()
        voices.speak(f"room/u{i % 50}", text, i)
        times.append(time.perf_counter() - t0)
    times.sort()
    return 1000 * statistics.median(times), 1000 * times[int(len(times) * 0.99)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--users", type=int, default=1000)
    parser.add_argument("--room-size", type=int, default=10)
    parser.add_argument("--rate", type=float, default=100.0, help="messages a second, over all rooms")
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--peer", type=int, default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.peer is not None:
        peer_server(args.peer)
        return
    rooms = (args.users + args.room_size - 1) // args.room_size
    p50, p99 = analysis_path()
    print(f"analysis-to-animation path per message: p50 {p50:.2f} ms, p99 {p99:.2f} ms (goal: p99 < 10 ms)")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        recipe = world_recipe(folder, rooms, args.room_size)
        base = [str(VCM), "chat", "serve", str(recipe), "--work", str(folder / "work"), "--db",
                str(folder / "chat.sqlite")]
        print(f"{args.users} users in {rooms} rooms of {args.room_size}, {args.rate:g} messages/s for "
              f"{args.seconds:g} s, loopback")

        for label, argv in (("peer: bare aiohttp broadcast", [sys.executable, __file__, "--peer"]),
                            ("vcm chat, one process", [*base, "--port"])):
            port = free_port()
            proc = start([*argv, str(port)], port, folder / f"{label.split(':')[0].replace(' ', '-')}.log")
            try:
                r = asyncio.run(run_load([f"ws://127.0.0.1:{port}/ws"], args.users, args.room_size, args.rate,
                                         args.seconds, [proc.pid]))
                report(label, r)
            finally:
                proc.terminate()
                proc.wait(10)

        redis = shutil.which("redis-server")
        if redis is None:
            print("two processes with Redis: not measured (apt install redis-server)")
            return
        rport = free_port()
        rproc = subprocess.Popen([redis, "--port", str(rport), "--save", "", "--appendonly", "no"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        procs = []
        try:
            time.sleep(0.5)
            ports = [free_port(), free_port()]
            (folder / "chat.sqlite").unlink(missing_ok=True)
            for k, p in enumerate(ports):
                procs.append(start([*base, "--port", str(p), "--redis", f"redis://127.0.0.1:{rport}/0"], p,
                                   folder / f"two{k}.log"))
            r = asyncio.run(run_load([f"ws://127.0.0.1:{p}/ws" for p in ports], args.users, args.room_size,
                                     args.rate, args.seconds, [p.pid for p in procs]))
            report("vcm chat, two processes and Redis", r)
        finally:
            for p in procs:
                p.terminate()
                p.wait(10)
            rproc.kill()
            rproc.wait(5)


if __name__ == "__main__":
    main()
