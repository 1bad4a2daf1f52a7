"""Type-check with mypy every module that is compiled: what mypyc compiles (each
plugin's ``COMPILED`` tuple) and what numba compiles (its ``JIT`` tuple).

mypyc trusts the annotations of what it compiles, so these modules must be clean; the
compiled build checks types at run time only where they are not. numba infers its own
types, and the annotations say what it is given. Run by scripts/test.sh.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def compiled_modules() -> list[tuple[Path, list[str]]]:
    """``(the plugin's src folder, [module paths relative to it])`` for each plugin with a build."""
    out = []
    for init in sorted(ROOT.glob("plugins/*/src/*/__init__.py")):
        tree = ast.parse(init.read_text())
        names = [name for node in tree.body if isinstance(node, ast.Assign)
                 and getattr(node.targets[0], "id", None) in ("COMPILED", "JIT")
                 for name in ast.literal_eval(node.value)]
        if names:
            src = init.parent.parent
            out.append((src, [f"{init.parent.name}/{name}.py" for name in names]))
    return out


def main() -> int:
    status = 0
    for src, modules in compiled_modules():
        print(f"mypy: {src.relative_to(ROOT)}: {', '.join(modules)}", flush=True)
        done = subprocess.run([sys.executable, "-m", "mypy", "--ignore-missing-imports", *modules], cwd=src,
                              check=False)
        status = status or done.returncode
    return status


if __name__ == "__main__":
    raise SystemExit(main())
