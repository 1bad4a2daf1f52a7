"""The README's pictures of the chat: three members at the Helsinki table, in 3D and 2D.

    .venv/bin/python plugins/chat/scripts/screenshots.py [--out docs/img]

Serves ``recipes/chat.yaml`` (the world is built on first use), opens three pages in
headless Chromium (Debian's ``chromium``, through Playwright), has them talk, and
takes the third member's view while the bubbles show.
"""

from __future__ import annotations

import argparse
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[3]
ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-dev-shm-usage"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "img")
    parser.add_argument("--recipe", type=Path, default=ROOT / "recipes" / "chat.yaml")
    args = parser.parse_args()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    db = args.out / ".chat-screenshots.sqlite"
    server = subprocess.Popen([str(Path(sys.executable).with_name("vcm")), "chat", "serve", str(args.recipe),
                               "--port", str(port), "--db", str(db)])
    try:
        for _ in range(1200):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
                break
            except OSError:
                time.sleep(0.5)
        url = f"http://127.0.0.1:{port}"
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=shutil.which("chromium"), args=ARGS)
            pages = {}
            for name, seed in (("Ann", 3), ("Bob", 8), ("Cy", 5)):
                page = browser.new_page(viewport={"width": 1280, "height": 720})
                page.goto(f"{url}/?name={name}&room=lobby&seed={seed}&join=1")
                page.wait_for_function("window.vcmChat && window.vcmChat.ready", timeout=120_000)
                pages[name] = page
            view = pages["Cy"]
            view.wait_for_function("Object.values(window.vcmChat.state().members).filter(m => m.loaded).length === 3",
                                   timeout=120_000)
            for who, text in (("Ann", "I am so happy to see you all!"), ("Bob", "Wow, what a surprise!")):
                pages[who].fill("#text", text)
                pages[who].click("#send button")
                time.sleep(0.9)
            view.screenshot(path=str(args.out / "chat_3d.png"))
            pages["Ann"].fill("#text", "I hate waiting for the tram in the rain.")
            pages["Ann"].click("#send button")
            view.evaluate("window.vcmChat.setMode('2d')")
            time.sleep(1.2)
            view.screenshot(path=str(args.out / "chat_2d.png"))
            browser.close()
    finally:
        server.terminate()
        server.wait(20)
        db.unlink(missing_ok=True)
        for extra in db.parent.glob(db.name + "-*"):
            extra.unlink()
    print(f"wrote {args.out / 'chat_3d.png'} and {args.out / 'chat_2d.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
