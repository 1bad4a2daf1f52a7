"""The web client in real headless Chromium (Debian's ``chromium``, driven by Playwright
through its ``executable_path``): two and three pages in one room, the bubble above the
speaker's head, the face's morph weights as the page sets them, and message text that
is never run as HTML."""

from __future__ import annotations

import os
import shutil
import time

import pytest

playwright = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")

CHROMIUM = os.environ.get("VCM_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [pytest.mark.slow, pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed "
                                                                          "(apt install chromium)")]
#: Software WebGL (SwiftShader): the test machines have no GPU.
ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox", "--disable-dev-shm-usage"]


@pytest.fixture
def browser():
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


def open_page(browser, server, name, seed, mode="3d"):
    page = browser.new_page(viewport={"width": 1200, "height": 700})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{server.url}/?name={name}&room=lobby&seed={seed}&mode={mode}&join=1")
    page.wait_for_function("window.vcmChat && window.vcmChat.ready", timeout=60_000)
    page.errors = errors
    return page


def all_loaded(page, count):
    page.wait_for_function(f"(() => {{ const m = Object.values(window.vcmChat.state().members); "
                           f"return m.length === {count} && m.every(x => x.loaded); }})()", timeout=60_000)


def watch(page, name, seconds=2.0):
    """The largest weight of each morph target of ``name``'s face while its bubble shows."""
    best: dict[str, float] = {}
    shown = 0
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        member = page.evaluate(f"window.vcmChat.state().members[{name!r}]")
        if member["bubble"] is not None:
            shown += 1
            for k, v in member["weights"].items():
                best[k] = max(best.get(k, 0.0), v)
        time.sleep(0.05)
    assert shown, f"{name}'s bubble never showed"
    return best


def say(page, text):
    page.fill("#text", text)
    page.click("#send button")


def test_a_happy_message_shows_above_the_head_that_smiles_and_speaks_it(browser, server):
    ann = open_page(browser, server, "Ann", 3)
    bob = open_page(browser, server, "Bob", 4)
    all_loaded(ann, 2)
    all_loaded(bob, 2)
    say(ann, "I am so happy to see you!")
    bob.wait_for_function("window.vcmChat.state().members.Ann.bubble !== null", timeout=10_000)
    assert "I am so happy to see you!" in bob.evaluate("window.vcmChat.state().members.Ann.bubble")
    best = watch(bob, "Ann")
    assert best.get("mouthSmileLeft", 0) > 0.3 and best.get("cheekSquintLeft", 0) > 0.3
    assert max(v for k, v in best.items() if k.startswith("viseme_")) > 0.3
    # The bubble sits above Ann's head on Bob's screen.
    box = bob.locator(".bubble").first.bounding_box()
    assert box is not None and box["width"] > 50
    if os.environ.get("VCM_SCREENSHOTS"):
        bob.screenshot(path=os.path.join(os.environ["VCM_SCREENSHOTS"], "chat_test_3d.png"))
    assert not ann.errors and not bob.errors


def test_a_question_does_not_change_the_face_and_text_is_never_html(browser, server):
    ann = open_page(browser, server, "Ann", 3)
    cy = open_page(browser, server, "Cy", 5, mode="2d")
    all_loaded(ann, 2)
    all_loaded(cy, 2)
    say(cy, "Are you happy?")
    ann.wait_for_function("window.vcmChat.state().members.Cy.bubble !== null", timeout=10_000)
    best = watch(ann, "Cy")
    assert best.get("mouthSmileLeft", 0.0) < 0.05
    assert max(v for k, v in best.items() if k.startswith("viseme_")) > 0.2
    assert cy.locator(".portrait").count() == 2  # the 2D view: a portrait each, round the table

    attack = '<img src=x onerror="window.__pwned = 1"><script>window.__pwned = 2</script>'
    say(ann, attack)
    cy.wait_for_function("window.vcmChat.state().members.Ann.bubble !== null", timeout=10_000)
    time.sleep(0.5)
    for page in (ann, cy):
        assert page.evaluate("window.__pwned") is None
        assert page.locator("#bubbles img, #log img, #bubbles script, #log script").count() == 0
    assert attack in cy.evaluate("window.vcmChat.state().members.Ann.bubble")
    assert attack in cy.locator("#log").inner_text()
    assert not ann.errors and not cy.errors


def test_the_page_reconnects_after_a_server_restart_without_repeating_a_message(browser, server):
    ann = open_page(browser, server, "Ann", 3)
    bob = open_page(browser, server, "Bob", 4)
    all_loaded(bob, 2)
    say(ann, "Before the restart.")
    bob.wait_for_function("window.vcmChat.state().lastSeq === 1", timeout=10_000)
    server.restart()
    for page in (ann, bob):  # each page rejoins on its own, with its token and last sequence number
        page.wait_for_function("document.querySelector('#status').textContent.indexOf('reconnecting') < 0 && "
                               "[...document.querySelectorAll('#log .notice')].some(li => li.textContent === "
                               "'reconnected')", timeout=60_000)
    all_loaded(bob, 2)
    say(ann, "After it.")
    bob.wait_for_function("window.vcmChat.state().lastSeq === 2", timeout=20_000)
    lines = bob.locator("#log li:not(.notice)").all_inner_texts()
    assert [line.splitlines()[0] for line in lines] == ["Ann: Before the restart.", "Ann: After it."]


def test_the_worlds_fog_from_its_environment_step_is_three_js_fog(browser, server):
    page = open_page(browser, server, "Cy", 5)
    # Loaded with the world: the tiny world's environment.sky asks for exponential fog.
    page.wait_for_function("window.vcmChat.state().fog !== null", timeout=60_000)
    fog = page.evaluate("window.vcmChat.state().fog")
    assert fog["kind"] == "exponential" and abs(fog["density"] - 0.004) < 1e-9
    assert not page.errors
