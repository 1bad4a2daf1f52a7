"""The ``vpm`` output: every node's progressive record in one sidecar file.

The file is ``VCMPMS`` and a version (8 bytes), the node count (uint32), then per
node in scene order: the name's length (uint16) and UTF-8 bytes, the record's length
(uint32) and the record (:meth:`.record.ProgressiveMesh.to_bytes`), all little-endian.
"""

from __future__ import annotations

import struct
from pathlib import Path
from typing import ClassVar

from vcm_core.components import Exporter
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.params import Schema
from vcm_core.scene import Scene
from vcm_polygon_reductor.lods import RECORD_KEY
from vcm_polygon_reductor.record import ProgressiveMesh, RecordError

MAGIC = b"VCMPMS\x00\x01"


class SidecarExporter(Exporter):
    """Every node's progressive mesh record (from ``polygon_reductor.lods``) in one file."""

    name = "polygon_reductor.vpm"
    format = "vpm"
    suffixes = (".vpm",)
    params: ClassVar[Schema] = Schema()

    def write(self, scene: Scene, path: Path, ctx: StepContext) -> None:
        nodes = [n for n in scene.nodes if RECORD_KEY in n.attachments]
        if not nodes:
            raise InputError("the vpm output needs a polygon_reductor.lods step before it: no node has a record")
        with path.open("wb") as out:
            out.write(MAGIC + struct.pack("<I", len(nodes)))
            for node in nodes:
                name = node.name.encode("utf-8")
                data = node.attachments[RECORD_KEY]
                out.write(struct.pack("<H", len(name)) + name + struct.pack("<I", len(data)) + data)
        ctx.count("records", len(nodes))


def read(path: Path) -> dict[str, ProgressiveMesh]:
    """The records of a ``vpm`` file, by node name."""
    data = path.read_bytes()
    if data[:8] != MAGIC:
        raise RecordError(f"{path}: not a vcm sidecar (starts {data[:8]!r})")
    (count,) = struct.unpack_from("<I", data, 8)
    at, out = 12, {}
    for _ in range(count):
        (size,) = struct.unpack_from("<H", data, at)
        name = data[at + 2:at + 2 + size].decode("utf-8")
        (length,) = struct.unpack_from("<I", data, at + 2 + size)
        at += 6 + size
        out[name] = ProgressiveMesh.from_bytes(data[at:at + length])
        at += length
    return out
