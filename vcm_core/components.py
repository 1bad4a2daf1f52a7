"""Component base classes: what a plugin's hooks return.

A component is a class with a dotted ``name`` (``<plugin>.<component>``), a
docstring, and a typed parameter :class:`~vcm_core.params.Schema`. The runner makes
one instance per recipe step, with the step's validated parameters.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

from vcm_core.params import Issue, Schema

if TYPE_CHECKING:
    from vcm_core.context import StepContext
    from vcm_core.scene import Primitive, Scene

#: The kind names ``vcm plugins --json`` reports, keyed by hook.
KINDS = {
    "vcm_scene_generators": "generator",
    "vcm_shaders": "shader",
    "vcm_reducers": "reducer",
    "vcm_text_analysers": "text_analyser",
    "vcm_exporters": "exporter",
}

#: Kinds that can stand in a recipe's ``steps``.
STEP_KINDS = ("generator", "shader", "reducer")

#: The emotions a text analyser names and a face shows (the paper's six).
EMOTIONS = ("happy", "sad", "anger", "fear", "disgust", "surprise")


class Component(ABC):  # noqa: B024 - the kinds below declare the abstract methods
    """Base of every component; subclasses set ``name``, ``params`` and a docstring."""

    name: ClassVar[str] = ""
    kind: ClassVar[str] = ""
    params: ClassVar[Schema] = Schema()

    def __init__(self, **values: Any) -> None:
        checked, issues = self.params.validate(values)
        if issues:
            first = issues[0]
            where = ".".join(str(p) for p in first.path) or "(parameters)"
            raise ValueError(f"{self.name}: {where}: {first.message}")
        self.options: dict[str, Any] = checked

    @classmethod
    def configured(cls, options: dict[str, Any]) -> Component:
        """An instance with options the recipe validator has already checked.

        It goes through the component's own ``__init__``, as any instance does (the
        values, already converted, check again unchanged).
        """
        return cls(**options)

    @classmethod
    def check(cls, options: dict[str, Any]) -> list[Issue]:
        """Problems with valid ``options`` that only this component can see, before any step runs.

        The recipe validator calls it once the schema has passed (paths resolved,
        defaults filled), and reports each :class:`~vcm_core.params.Issue` at its key
        with the recipe's file:line, as it does schema errors: an input file of the
        wrong format, a shapefile without its ``.dbf``. Keep it cheap: read headers,
        not data. The default finds nothing.
        """
        return []

    @classmethod
    def summary(cls) -> str:
        """The first line of the docstring."""
        doc = (cls.__doc__ or "").strip()
        return doc.splitlines()[0] if doc else ""


class SceneGenerator(Component):
    """Adds content to a scene."""

    kind = "generator"
    #: Kinds of node (``"building"``) whose geometry this generator makes anew from
    #: their footprints, replacing what earlier steps gave them; those steps are told
    #: (:attr:`StepContext.rebuilt_later`) and may leave it out.
    rebuilds: ClassVar[frozenset[str]] = frozenset()

    @abstractmethod
    def generate(self, scene: Scene, ctx: StepContext) -> None:
        """See the class docstring."""


class Shader(Component):
    """Changes the look of a scene's nodes, as geometry and materials."""

    kind = "shader"

    @abstractmethod
    def shade(self, scene: Scene, ctx: StepContext) -> None:
        """See the class docstring."""


class Reducer(Component):
    """Lowers polygon counts; ``reduce_primitive`` does it for one mesh."""

    kind = "reducer"

    @abstractmethod
    def reduce_primitive(self, primitive: Primitive, target_faces: int) -> Primitive:
        """See the class docstring."""

    @abstractmethod
    def reduce(self, scene: Scene, ctx: StepContext) -> None:
        """See the class docstring."""


class TextAnalyser(Component):
    """Turns text into emotion markup (a JSON-ready mapping)."""

    kind = "text_analyser"

    @abstractmethod
    def analyse(self, text: str, speaker: str = "user") -> dict[str, Any]:
        """See the class docstring."""


class Exporter(Component):
    """Writes a scene to a file; ``format`` is what recipes name in ``outputs``."""

    kind = "exporter"
    format: ClassVar[str] = ""
    #: The file suffixes this format's files take, first the usual one (``(".glb",)``).
    #: A recipe naming an output with the suffix of another format is a recipe problem.
    suffixes: ClassVar[tuple[str, ...]] = ()

    @abstractmethod
    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        """Write to ``path`` (a temporary name the runner renames on success)."""


def run_step(component: Component, scene: Scene, ctx: StepContext) -> None:
    """Run a step component on the scene, whatever its kind."""
    if isinstance(component, SceneGenerator):
        component.generate(scene, ctx)
    elif isinstance(component, Shader):
        component.shade(scene, ctx)
    elif isinstance(component, Reducer):
        component.reduce(scene, ctx)
    else:
        raise TypeError(f"{component.name} is a {component.kind}, not a recipe step")
