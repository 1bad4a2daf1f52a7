"""``vcm emotion analyse`` loads only what text analysis needs: the commands of the
installed plugins and the analyser, no geometry, numerics or web stack, and none of the
standard library's slower imports that it has no use for. This is the start-up's import
budget; what start-up costs in time is measured in benchmarks/, not here."""

from __future__ import annotations

import json
import subprocess
import sys

#: Modules a text analysis has no use for.
HEAVY = ("numpy", "pyproj", "pyvista", "trimesh", "shapely", "aiohttp", "scipy", "PIL", "mapbox_earcut",
         "vcm_building_creator.shapes", "vcm_gis.buildings", "vcm_face.head", "vcm_chat.server", "vcm_core.scene",
         # The standard library's, each some milliseconds: entry points are read without
         # importlib.metadata, the lexicon's tables without importlib.resources, and the
         # other commands' modules defer what only their own runs need.
         "importlib.metadata", "importlib.resources", "email", "yaml", "csv", "zipfile", "tempfile", "logging",
         "hashlib", "subprocess",
         # The component machinery: the command makes its analyser directly.
         "vcm_core.components", "vcm_core.params")


def test_the_analyse_command_imports_no_geometry_numerics_or_web_stack():
    code = ("import sys, json, contextlib, io\n"
            "from vcm_core.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()) as out:\n"
            "    status = main(['emotion', 'analyse', '--json', 'I am so happy to see you!'])\n"
            f"print(json.dumps({{'status': status, 'emotion': json.loads(out.getvalue())['emotion'], "
            f"'loaded': [m for m in {HEAVY!r} if m in sys.modules]}}))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result == {"status": 0, "emotion": "happy", "loaded": []}


def test_document_mode_reads_every_clause_unless_told_otherwise(capsys):
    from vcm_core.cli import main

    assert main(["emotion", "analyse", "--document", "--json", "Investors were terrified."]) == 0
    assert json.loads(capsys.readouterr().out)["emotion"] == "fear"  # any: the investors' fear counts
    assert main(["emotion", "analyse", "--document", "--perspective", "speaker", "--json",
                 "Investors were terrified."]) == 0
    assert json.loads(capsys.readouterr().out)["emotion"] is None  # speaker: not the writer's own
    assert main(["emotion", "analyse", "--json", "Investors were terrified."]) == 0
    assert json.loads(capsys.readouterr().out)["emotion"] is None  # chat messages: the speaker's
