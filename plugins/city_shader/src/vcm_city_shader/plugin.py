"""vcm-city-shader's hook implementations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from vcm_core.plugin import hookimpl

if TYPE_CHECKING:
    from vcm_core.components import Shader


@hookimpl
def vcm_shaders() -> Sequence[type[Shader]]:
    from vcm_city_shader.style import Style

    return [Style]
