"""The entry-point reader (vcm_core.plugin.entry_points) finds what importlib.metadata finds."""

from __future__ import annotations

import importlib.metadata
import subprocess
import sys
import textwrap
import zipfile

import pytest

from vcm_core.plugin import entry_points as ep


def described(found) -> list[tuple[str, str, str, str]]:
    return [(e.name, e.value, e.dist.metadata["name"], e.dist.version) for e in found]


@pytest.mark.parametrize("group", ["vcm", "console_scripts", "pytest11"])
def test_the_installed_entry_points_are_importlib_metadata_s(group):
    ours = described(ep.entry_points(group))
    theirs = described(importlib.metadata.entry_points(group=group))
    assert ours, f"no {group} entry points installed"
    assert sorted(ours) == sorted(theirs)


def dist_info(site, folder: str, name: str, version: str, entry_points: str | None) -> None:
    info = site / folder
    info.mkdir(parents=True)
    header = "Metadata-Version: 2.1" if folder.endswith(".dist-info") else "Metadata-Version: 1.0"
    (info / ("METADATA" if folder.endswith(".dist-info") else "PKG-INFO")).write_text(
        f"{header}\nName: {name}\nVersion: {version}\nSummary: s\n\nName: not a header\n")
    if entry_points is not None:
        (info / "entry_points.txt").write_text(textwrap.dedent(entry_points))


@pytest.fixture
def sites(tmp_path, monkeypatch):
    """Two folders on sys.path: the first shadows a distribution of the second."""
    first, second = tmp_path / "first", tmp_path / "second"
    dist_info(first, "Vcm.Thing-2.0.dist-info", "Vcm.Thing", "2.0", """\
        # a comment
        [console_scripts]
        thing = thing.cli:main

        [vcm]
        thing = thing.plugin
        other = thing.sub:obj.attr [extra]
        """)
    dist_info(first, "old_style-0.1.egg-info", "old-style", "0.1", "[vcm]\nold = old_style\n")
    dist_info(first, "plain-1.0.dist-info", "plain", "1.0", None)
    (first / "loose-1.0.egg-info").write_text("Metadata-Version: 1.0\nName: loose\n")  # a file, not a folder
    dist_info(second, "vcm_thing-1.0.dist-info", "vcm-thing", "1.0", "[vcm]\nshadowed = thing.old\n")
    dist_info(second, "later-3.dist-info", "later", "3", "[vcm]\nlater = later_mod\n")
    monkeypatch.setattr(sys, "path", [str(first), str(tmp_path / "missing"), str(second)])
    importlib.metadata.FastPath.__new__.cache_clear()
    return first, second


def test_distributions_are_read_as_importlib_metadata_reads_them(sites):
    ours = described(ep.entry_points("vcm"))
    theirs = described(importlib.metadata.entry_points(group="vcm"))
    assert sorted(ours) == sorted(theirs)
    assert ("other", "thing.sub:obj.attr [extra]", "Vcm.Thing", "2.0") in ours
    assert not any(name == "shadowed" for name, *_ in ours), "the first vcm-thing on sys.path wins"
    assert ("old", "old_style", "old-style", "0.1") in ours and ("later", "later_mod", "later", "3") in ours


def test_an_entry_point_loads_its_module_and_attributes(sites):
    first, _ = sites
    (first / "thing").mkdir()
    (first / "thing" / "__init__.py").write_text("")
    (first / "thing" / "sub.py").write_text("class obj:\n    attr = 42\n")
    other = next(e for e in ep.entry_points("vcm") if e.name == "other")
    try:
        assert other.load() == 42
    finally:
        for name in ("thing", "thing.sub"):
            sys.modules.pop(name, None)


def test_a_zip_on_the_path_is_left_to_importlib_metadata(tmp_path, monkeypatch):
    archive = tmp_path / "plugins.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.writestr("zipped-1.0.dist-info/METADATA", "Metadata-Version: 2.1\nName: zipped\nVersion: 1.0\n")
        zf.writestr("zipped-1.0.dist-info/entry_points.txt", "[vcm]\nzipped = zipped_mod\n")
    monkeypatch.setattr(sys, "path", [str(archive)])
    found = ep.entry_points("vcm")
    assert [(e.name, e.value, e.dist.metadata["name"]) for e in found] == [("zipped", "zipped_mod", "zipped")]


def test_reading_the_commands_imports_no_importlib_metadata():
    """What every ``vcm`` command does first; the commands that need components import
    more (their geometry libraries import importlib.metadata themselves)."""
    code = ("import sys\n"
            "from vcm_core.registry import Commands\n"
            "commands = Commands()\n"
            "print(len(commands.commands), 'importlib.metadata' in sys.modules, 'email' in sys.modules)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    count, metadata, email = done.stdout.split()[-3:]
    assert int(count) >= 8 and (metadata, email) == ("False", "False")
