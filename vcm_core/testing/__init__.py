"""Test helpers for plugin authors: contract suites and fixtures.

Installed as a pytest plugin (entry point ``pytest11``), so a plugin's tests get the
fixtures without importing anything; subclass a contract suite to check a component::

    from vcm_core.testing import GeneratorContract

    class TestMyGenerator(GeneratorContract):
        component = "myplugin.things"

        def valid_params(self, tmp_path):
            return {"count": 3}
"""

from vcm_core.testing.compiled import CompiledContract
from vcm_core.testing.contracts import (
    CommandContract,
    ComponentContract,
    ExporterContract,
    GeneratorContract,
    ReducerContract,
    ShaderContract,
    TextAnalyserContract,
    recipe_error,
    run_component,
    scene_digest,
)

__all__ = [
    "CommandContract",
    "CompiledContract",
    "ComponentContract",
    "ExporterContract",
    "GeneratorContract",
    "ReducerContract",
    "ShaderContract",
    "TextAnalyserContract",
    "recipe_error",
    "run_component",
    "scene_digest",
]
