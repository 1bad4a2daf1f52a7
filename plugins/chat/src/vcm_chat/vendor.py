"""Copy the web client's three.js files from npm's ``three`` package into the package
(``web/vendor``), so that the page loads them from this server and nothing at run time
comes from elsewhere. ``scripts/setup.sh`` runs it after ``npm install``::

    python -m vcm_chat.vendor [--from NODE_MODULES]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
from pathlib import Path

from vcm_chat.server import VENDOR_FILES, WEB

#: Where each vendored file comes from inside npm's ``three`` package.
SOURCES = {"three.module.js": "build/three.module.js", "three.core.js": "build/three.core.js",
           **{f: f.replace("addons/", "examples/jsm/", 1) for f in VENDOR_FILES if f.startswith("addons/")}}


def node_modules() -> Path | None:
    """``$VCM_NODE_MODULES``, else the first ``node_modules`` holding three from here upwards."""
    given = os.environ.get("VCM_NODE_MODULES")
    if given:
        return Path(given)
    for folder in [Path.cwd(), *Path.cwd().parents, *Path(__file__).resolve().parents]:
        if (folder / "node_modules" / "three" / "package.json").exists():
            return folder / "node_modules"
    return None


def vendor(modules: Path, dest: Path = WEB / "vendor") -> str:
    """Copy the files; return three's version."""
    three = modules / "three"
    version = json.loads((three / "package.json").read_text())["version"]
    for name in VENDOR_FILES:
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(three / SOURCES[name], target)
    (dest / "VERSION").write_text(f"three {version}\n")
    return version


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--from", dest="modules", type=Path, default=None, help="the node_modules folder")
    args = parser.parse_args(argv)
    modules = args.modules or node_modules()
    if modules is None or not (modules / "three").exists():
        print("vcm_chat.vendor: npm's three package was not found: run 'npm install' in the repository root, "
              "or give --from NODE_MODULES", file=sys.stderr)
        return 1
    print(f"vcm-chat: three {vendor(modules)} copied into {WEB / 'vendor'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
