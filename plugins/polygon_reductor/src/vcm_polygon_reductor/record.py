"""The progressive mesh: a base mesh and the ordered vertex splits that refine it.

Made from a collapse sequence (:mod:`.collapse`), in Hoppe's order: vertices and faces
are renumbered so that the base (coarsest) mesh's come first and each vertex split
reveals the next vertex and the next faces. The record then needs, per split, only
the vertex it splits from (``parent``) and how many faces it reveals (``revealed``):

- the mesh after ``i`` splits has the first ``base_vertices + i`` vertices and the first
  ``base_faces + revealed[:i].sum()`` faces, each corner taken from the full mesh and
  mapped to its nearest ancestor that is present (a vertex's parent always comes
  before it);
- so the full mesh (every split applied) is the input, bit for bit, and collapsing
  back (undoing splits) gives each coarser level exactly.

``docs/polygon-reductor.md`` documents the binary form (:meth:`ProgressiveMesh.to_bytes`),
which goes into the GLB and into the ``vpm`` sidecar file.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

import numpy as np

from vcm_polygon_reductor.collapse import Sequence

MAGIC = b"VCMPM\x00\x01\x00"  # "VCMPM", format version 1
_HEADER = struct.Struct("<8s8I")
#: Header flags.
HAS_UV_MAPS, FLOAT64 = 1, 2


class RecordError(ValueError):
    """A progressive-mesh record that does not parse."""


@dataclass
class ProgressiveMesh:
    """See the module docstring. Arrays are in progressive order."""

    positions: np.ndarray  # (n, 3) float64, or float32 when the input was
    faces: np.ndarray  # (m, 3) uint32, full-resolution corners
    material: np.ndarray  # (m,) uint16
    parent: np.ndarray  # (splits,) uint32: the vertex split i splits from
    revealed: np.ndarray  # (splits,) uint8: faces split i reveals
    error_m: np.ndarray  # (splits + 1,) float32: deviation of the mesh after i splits
    vertex_order: np.ndarray  # (n,) uint32: each vertex's index in the input mesh
    face_order: np.ndarray  # (m,) uint32: each face's index in the input mesh
    base_vertices: int
    base_faces: int
    uv_maps: np.ndarray | None = None  # (m, 2, 4) float32

    @property
    def splits(self) -> int:
        return int(len(self.parent))

    @property
    def face_ends(self) -> np.ndarray:
        """The face count after 0, 1, ..., ``splits`` splits."""
        return self.base_faces + np.concatenate([[0], np.cumsum(self.revealed, dtype=np.int64)])

    @classmethod
    def from_sequence(cls, positions: np.ndarray, faces: np.ndarray, material: np.ndarray, seq: Sequence,
                      uv_maps: np.ndarray | None = None, dtype: np.dtype | None = None) -> ProgressiveMesh:
        """Renumber a mesh in progressive order from its collapse sequence (positions kept
        in ``dtype``, float64 by default)."""
        n, m = len(positions), len(faces)
        moved = np.asarray(seq.moved, dtype=np.int64)
        onto = np.asarray(seq.onto, dtype=np.int64)
        present = np.ones(n, bool)
        present[moved] = False
        used = np.zeros(n, bool)
        used[faces.reshape(-1)] = True
        base = np.flatnonzero(present & used)
        # Split i undoes collapse K-1-i: the last vertex collapsed is the first revealed.
        vertex_order = np.concatenate([base, moved[::-1]])
        new_index = np.full(n, -1, np.int64)
        new_index[vertex_order] = np.arange(len(vertex_order))
        dies = np.asarray(seq.dies, dtype=np.int64)
        splits = len(moved)
        # Faces of the base first (in input order), then by the split that reveals them.
        reveal = np.where(dies < 0, -1, splits - 1 - dies)
        face_order = np.lexsort((np.arange(m), reveal))
        revealed = np.bincount(reveal[reveal >= 0], minlength=splits).astype(np.uint8) if splits \
            else np.zeros(0, np.uint8)
        deviation = np.maximum.accumulate(np.asarray(seq.deviation, np.float64)) if splits else np.zeros(0)
        # After i splits, the collapses 0 .. K-1-i are still applied.
        error = np.concatenate([deviation[::-1], [0.0]]).astype(np.float32)
        return cls(positions=positions[vertex_order].astype(dtype or np.float64),
                   faces=new_index[faces[face_order]].astype(np.uint32),
                   material=material[face_order].astype(np.uint16), parent=new_index[onto[::-1]].astype(np.uint32),
                   revealed=revealed, error_m=error, vertex_order=vertex_order.astype(np.uint32),
                   face_order=face_order.astype(np.uint32), base_vertices=len(base),
                   base_faces=int((dies < 0).sum()),
                   uv_maps=None if uv_maps is None else uv_maps[face_order].astype(np.float32))

    def ancestors(self, splits: int) -> np.ndarray:
        """Each vertex's representative after ``splits`` splits: itself if present, else
        its nearest present ancestor (pointer jumping: log-depth vectorised passes)."""
        n = len(self.positions)
        present = self.base_vertices + splits
        rep = np.arange(n, dtype=np.int64)
        rep[self.base_vertices:] = self.parent
        rep[:present] = np.arange(present)
        while True:
            hop = rep[rep]
            if np.array_equal(hop, rep):
                return rep
            rep = hop

    def level(self, splits: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The mesh after ``splits`` splits: positions, faces and each face's index in
        progressive order (for its material and UVs)."""
        if not 0 <= splits <= self.splits:
            raise ValueError(f"{splits} splits asked of a record with {self.splits}")
        faces_end = int(self.face_ends[splits])
        rep = self.ancestors(splits)
        faces = rep[self.faces[:faces_end]]
        return self.positions[:self.base_vertices + splits], faces, np.arange(faces_end)

    def original(self) -> tuple[np.ndarray, np.ndarray]:
        """The input mesh in its own order, from the full record: positions and faces."""
        positions = np.empty_like(self.positions)
        positions[self.vertex_order] = self.positions
        faces = np.empty_like(self.faces)
        faces[self.face_order] = self.vertex_order[self.faces]
        return positions, faces

    def splits_for(self, error_m: float) -> int:
        """The fewest splits whose mesh deviates by at most ``error_m`` metres."""
        ok = np.flatnonzero(self.error_m <= error_m)
        return int(ok[0]) if len(ok) else self.splits

    def to_bytes(self) -> bytes:
        """The record's binary form (little-endian; ``docs/polygon-reductor.md``)."""
        flags = (HAS_UV_MAPS if self.uv_maps is not None else 0) | \
            (FLOAT64 if self.positions.dtype == np.float64 else 0)
        parts = [_HEADER.pack(MAGIC, len(self.positions), len(self.faces), self.base_vertices, self.base_faces,
                              self.splits, flags, 0, 0),
                 self.positions.astype("<f8" if flags & FLOAT64 else "<f4").tobytes(),
                 self.faces.astype("<u4").tobytes(), self.material.astype("<u2").tobytes(),
                 self.parent.astype("<u4").tobytes(), self.revealed.astype("u1").tobytes(),
                 self.error_m.astype("<f4").tobytes(), self.vertex_order.astype("<u4").tobytes(),
                 self.face_order.astype("<u4").tobytes()]
        if self.uv_maps is not None:
            parts.append(self.uv_maps.astype("<f4").tobytes())
        body = b"".join(parts)
        return body + b"\x00" * (-len(body) % 4)

    @classmethod
    def from_bytes(cls, data: bytes) -> ProgressiveMesh:
        """Read :meth:`to_bytes`'s form back; a :class:`RecordError` says what is wrong."""
        if len(data) < _HEADER.size:
            raise RecordError(f"a record needs at least {_HEADER.size} bytes, this has {len(data)}")
        magic, n, m, base_v, base_f, splits, flags, _, _ = _HEADER.unpack_from(data)
        if magic != MAGIC:
            raise RecordError(f"not a vcm progressive mesh (starts {magic!r}, expected {MAGIC!r})")
        if splits != n - base_v:
            raise RecordError(f"the header's counts disagree: {n} vertices, {base_v} in the base, {splits} splits")
        layout = [("positions", "<f8" if flags & FLOAT64 else "<f4", (n, 3)), ("faces", "<u4", (m, 3)),
                  ("material", "<u2", (m,)), ("parent", "<u4", (splits,)), ("revealed", "u1", (splits,)),
                  ("error_m", "<f4", (splits + 1,)), ("vertex_order", "<u4", (n,)), ("face_order", "<u4", (m,))]
        if flags & HAS_UV_MAPS:
            layout.append(("uv_maps", "<f4", (m, 2, 4)))
        at, arrays = _HEADER.size, {}
        for name, dtype, shape in layout:
            size = int(np.prod(shape)) * np.dtype(dtype).itemsize
            if at + size > len(data):
                raise RecordError(f"the record is cut off in its {name} ({len(data)} bytes)")
            arrays[name] = np.frombuffer(data, dtype=dtype, count=int(np.prod(shape)), offset=at).reshape(shape)
            at += size
        return cls(base_vertices=base_v, base_faces=base_f, **arrays)  # type: ignore[arg-type]



class Batch:
    """Many records numbered one after another, to replay a whole city at once.

    Made once (it concatenates the records); :meth:`replay` then cuts every record at
    its own split count in a few vectorised passes, with no loop over the records.
    """

    def __init__(self, records: list[ProgressiveMesh]) -> None:
        self.records = records
        sizes = np.array([len(r.positions) for r in records], dtype=np.int64)
        counts = np.array([len(r.faces) for r in records], dtype=np.int64)
        self.vertex_start = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        self.face_start = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
        self.vertex_owner = np.repeat(np.arange(len(records)), sizes)
        self.face_owner = np.repeat(np.arange(len(records)), counts)
        base = np.array([r.base_vertices for r in records], dtype=np.int64)
        # Each vertex's split (0 for the base's: present after any number of splits).
        local = np.arange(int(sizes.sum()), dtype=np.int64) - self.vertex_start[self.vertex_owner]
        self.vertex_needs = np.maximum(local - base[self.vertex_owner] + 1, 0)
        self.full = np.array([r.splits for r in records], dtype=np.int64)
        self.index = np.arange(int(sizes.sum()), dtype=np.int32)  # int32: half the memory traffic
        self.parent = self.index.copy()
        for r, start in zip(records, self.vertex_start):
            self.parent[start + r.base_vertices:start + len(r.positions)] = r.parent.astype(np.int32) + start
        # Each face's split count from which it is present.
        self.face_needs = np.concatenate([np.searchsorted(r.face_ends, np.arange(len(r.faces)), side="right")
                                          for r in records]) if records else np.zeros(0, np.int64)
        self.faces = np.concatenate([r.faces.astype(np.int32) + np.int32(start) for r, start in
                                     zip(records, self.vertex_start)]) if records else np.zeros((0, 3), np.int32)
        self.face_offset = self.vertex_start[self.face_owner].astype(np.int32)[:, None]

    def replay(self, splits: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every record after its number of ``splits``: the faces of all of them, each
        record's vertices numbered from its own 0, and which record each face is of."""
        splits = np.asarray(splits, dtype=np.int64)
        if len(splits) != len(self.records) or (splits < 0).any() or (splits > self.full).any():
            raise ValueError("give one split count per record, from 0 to its number of splits")
        present = self.vertex_needs <= splits[self.vertex_owner]
        rep = np.where(present, self.index, self.parent)
        while not present[rep].all():  # each pass halves the distance to a present ancestor
            rep = rep[rep]
        keep = self.face_needs <= splits[self.face_owner]
        if keep.all():
            return rep[self.faces] - self.face_offset, self.face_owner
        return rep[self.faces[keep]] - self.face_offset[keep], self.face_owner[keep]


def replay(records: list[ProgressiveMesh], splits: list[int]) -> list[np.ndarray]:
    """Every record's faces after its number of ``splits``: the same as
    ``[r.level(s)[1] for r, s in zip(records, splits)]``, through one :class:`Batch`."""
    faces, owner = Batch(records).replay(np.asarray(splits))
    bounds = np.searchsorted(owner, np.arange(len(records) + 1))
    return [faces[bounds[i]:bounds[i + 1]] for i in range(len(records))]
