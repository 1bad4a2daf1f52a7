"""Recipe problems with their file:line:column and key path."""

from __future__ import annotations

from dataclasses import dataclass

from vcm_core.errors import VcmError


@dataclass(frozen=True)
class Mark:
    """A position in a file, 1-based."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


def format_path(path: tuple[str | int, ...]) -> str:
    """``("steps", 0, "with", "source")`` -> ``steps[0].with.source``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a recipe."""

    mark: Mark
    path: tuple[str | int, ...]
    message: str
    hints: tuple[str, ...] = ()

    def __str__(self) -> str:
        lines = [f"{self.mark}: error: {self.message}", f"  ==> At key: {format_path(self.path)}"]
        lines += [f"  {hint}" for hint in self.hints if hint]
        return "\n".join(lines)


class RecipeError(VcmError):
    """A recipe that cannot run; ``problems`` lists everything found, in file order."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = sorted(problems, key=lambda p: (p.mark.file, p.mark.line, p.mark.column))
        count = len(self.problems)
        head = f"recipe has {count} problem{'s' if count != 1 else ''}:"
        super().__init__("\n".join([head, *map(str, self.problems)]))
