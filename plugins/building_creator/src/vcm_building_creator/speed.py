"""Speed helpers for the roof pipeline: sorting, union-find and typed vectors on unboxed
numbers, kept out of the geometry so that it reads as geometry.

Each does what a one-line Python expression would (``sorted(range(n), key=...)``, a
dict of counts, ``[0] * n``), without making a Python object per item once compiled
by mypyc; ``docs/speed.md`` says why each is here and what it saves.
"""

from __future__ import annotations

from typing import Final

from librt.vecs import append, vec
from mypy_extensions import i64

#: Up to this many values, :func:`order_by` sorts by insertion (no Python calls).
_INSERTION_SORT_MAX: Final = 64


def zeros(n: i64) -> vec[i64]:
    """``n`` zeros, to fill in by index."""
    out: vec[i64] = vec[i64]()
    for _turn in range(n):
        out = append(out, 0)
    return out


def has(values: vec[i64], value: i64) -> bool:
    """Whether ``value`` is one of ``values`` (a scan: the vectors asked are a handful long)."""
    for i in range(len(values)):
        if values[i] == value:
            return True
    return False


def order_by(values: vec[float]) -> vec[i64]:
    """The indices of ``values`` in ascending order of value (ties in index order)."""
    n = len(values)
    order: vec[i64] = vec[i64]()
    if n > _INSERTION_SORT_MAX:
        listed = [values[i] for i in range(n)]
        for i in sorted(range(n), key=listed.__getitem__):
            order = append(order, i)
        return order
    for i in range(n):
        order = append(order, i)
        v = values[i]
        k = i
        while k > 0 and values[order[k - 1]] > v:
            order[k] = order[k - 1]
            k -= 1
        order[k] = i
    return order


def lexical_order(xs: vec[float], ys: vec[float], zs: vec[float]) -> vec[i64]:
    """The indices of the points (``xs[i]``, ``ys[i]``, ``zs[i]``) sorted by x, then y,
    then z (ties in index order): a merge sort, bottom up."""
    n = len(xs)
    a: vec[i64] = vec[i64]()
    b: vec[i64] = vec[i64]()
    for i in range(n):
        a, b = append(a, i), append(b, i)
    width: i64 = 1
    while width < n:
        lo: i64 = 0
        while lo < n:
            mid, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j, k = lo, mid, lo
            while i < mid and j < hi:
                p, q = a[i], a[j]
                if xs[q] < xs[p] or (xs[q] == xs[p] and (ys[q] < ys[p] or (ys[q] == ys[p] and zs[q] < zs[p]))):
                    b[k] = q
                    j += 1
                else:
                    b[k] = p
                    i += 1
                k += 1
            while i < mid:
                b[k] = a[i]
                i += 1
                k += 1
            while j < hi:
                b[k] = a[j]
                j += 1
                k += 1
            lo = hi
        a, b = b, a
        width *= 2
    return a


def number_points(xs: vec[float], ys: vec[float], zs: vec[float]) -> vec[i64]:
    """For each point (``xs[i]``, ``ys[i]``, ``zs[i]``), a number shared by exactly the
    points of the same coordinates (0, 1, ... in lexical order)."""
    n = len(xs)
    order = lexical_order(xs, ys, zs)
    number = zeros(n)
    count: i64 = 0
    for r in range(n):
        i = order[r]
        if r:
            j = order[r - 1]
            if xs[i] != xs[j] or ys[i] != ys[j] or zs[i] != zs[j]:
                count += 1
        number[i] = count
    return number


def each_twice(keys: list[int]) -> bool:
    """Whether every value in ``keys`` comes exactly twice (sorts ``keys``: a sort of small
    ints costs less than counting them in a dict, which boxes every count)."""
    keys.sort()
    n = len(keys)
    if n % 2:
        return False
    for i in range(0, n, 2):
        if keys[i] != keys[i + 1] or (i + 2 < n and keys[i + 2] == keys[i]):
            return False
    return True


def identity(n: i64) -> vec[i64]:
    """0, 1, ..., n - 1: a union-find forest in which every item is its own root."""
    out: vec[i64] = vec[i64]()
    for i in range(n):
        out = append(out, i)
    return out


def root(roots: vec[i64], i: i64) -> i64:
    """The root of ``i`` in a union-find forest (halving the path on the way)."""
    while roots[i] != i:
        roots[i] = roots[roots[i]]
        i = roots[i]
    return i


def with_point(coords: vec[float], x: float, y: float, z: float) -> vec[float]:
    """``coords`` with one more point (a vec grows in place where it has room, as a list does)."""
    coords = append(coords, x)
    coords = append(coords, y)
    return append(coords, z)
