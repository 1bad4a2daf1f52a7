"""The straight skeleton of a simple polygon, and the hipped roof it defines.

Each edge of the footprint moves inward at unit speed; the polygon's vertices
slide along the angle bisectors. Two kinds of events change the wavefront: an edge
shrinks to nothing (its two vertices meet), or a reflex vertex runs into an edge
and splits the polygon in two. The traces of the vertices are the skeleton's arcs;
every original edge sweeps one face, and a point's distance from its face's edge
is the time the wavefront reached it, so a roof of pitch ``p`` has height
``t * tan(p)`` there.

Event-driven, after Felkel and Obdrzalek (1998), recomputing all candidate events
after each one: O(n^3) for n vertices, about a millisecond for a building footprint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

EPS = 1e-9


class SkeletonError(ValueError):
    """The polygon is not simple enough (or too degenerate) for a straight skeleton."""


@dataclass
class _Vertex:
    origin: np.ndarray  # position at time t0
    t0: float
    velocity: np.ndarray
    left: int  # index of the original edge arriving at this vertex
    right: int  # index of the original edge leaving it

    def at(self, t: float) -> np.ndarray:
        return self.origin + self.velocity * (t - self.t0)

    def reflex(self, normals: np.ndarray) -> bool:
        # For a counter-clockwise polygon, a right turn from the arriving edge's
        # direction to the leaving edge's direction is a reflex vertex.
        a, b = normals[self.left], normals[self.right]
        return float(a[0] * b[1] - a[1] * b[0]) < -EPS


@dataclass(frozen=True)
class Arc:
    """A skeleton arc from (start, t_start) to (end, t_end), between two edges' faces."""

    start: tuple[float, float]
    t_start: float
    end: tuple[float, float]
    t_end: float
    left: int
    right: int


def _velocity(na: np.ndarray, nb: np.ndarray) -> np.ndarray:
    """The vertex velocity that keeps both adjacent edges moving inward at unit speed."""
    det = na[0] * nb[1] - na[1] * nb[0]
    if abs(det) < 1e-12:
        if float(np.dot(na, nb)) > 0:
            return na.copy()  # collinear edges: the vertex moves with them
        # Antiparallel edges whose wavefronts have met: the region between them has no
        # width left, so the vertex stays where it is while the rest of its wavefront
        # collapses onto it (a ridge's end).
        return np.zeros(2)
    # Solve v . na = 1, v . nb = 1.
    return np.array([(nb[1] - na[1]) / det, (na[0] - nb[0]) / det])


def _clean(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise, without repeated or collinear vertices."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2).tolist()
    if len(pts) > 1 and math.isclose(pts[0][0], pts[-1][0], rel_tol=1e-5, abs_tol=1e-8) and \
            math.isclose(pts[0][1], pts[-1][1], rel_tol=1e-5, abs_tol=1e-8):
        pts = pts[:-1]
    n = len(pts)
    area = 0.5 * sum(pts[i][0] * pts[(i + 1) % n][1] - pts[i][1] * pts[(i + 1) % n][0] for i in range(n))
    if area < 0:
        pts = pts[::-1]
    changed = True
    while changed and len(pts) >= 3:
        changed = False
        keep = []
        n = len(pts)
        for i in range(n):
            (ax, ay), (bx, by), (cx, cy) = pts[i - 1], pts[i], pts[(i + 1) % n]
            ab = math.hypot(bx - ax, by - ay)
            if ab < 1e-9:
                changed = True
                continue
            cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
            if abs(cross) < 1e-12 * max(1.0, ab * math.hypot(cx - bx, cy - by)) and \
                    (bx - ax) * (cx - bx) + (by - ay) * (cy - by) > 0:
                changed = True
                continue
            keep.append(pts[i])
        pts = keep
    if len(pts) < 3:
        raise SkeletonError("fewer than three distinct vertices")
    return np.array(pts, dtype=np.float64)


def straight_skeleton(points: np.ndarray, holes=()) -> tuple[list[np.ndarray], list[Arc]]:
    """The cleaned rings (outline counter-clockwise first, then holes clockwise) and the
    skeleton arcs of a polygon. Edges are numbered ring after ring."""
    rings = [_clean(points)] + [_clean(h)[::-1] for h in holes]
    pts = np.concatenate(rings)
    starts = np.cumsum([0] + [len(r) for r in rings])
    nxt = np.arange(1, len(pts) + 1)
    nxt[starts[1:] - 1] = starts[:-1]
    d = pts[nxt] - pts
    d /= np.linalg.norm(d, axis=1)[:, None]
    normals = np.column_stack([-d[:, 1], d[:, 0]])  # to the left: into the polygon's material
    lavs: list[list[_Vertex]] = []
    for r in range(len(rings)):
        a, b = starts[r], starts[r + 1]
        ring_lav = []
        for i in range(a, b):
            prev = i - 1 if i > a else b - 1
            ring_lav.append(_Vertex(pts[i].copy(), 0.0, _velocity(normals[prev], normals[i]), prev, i))
        lavs.append(ring_lav)
    n = len(pts)
    arcs: list[Arc] = []
    now = 0.0
    rows = _RowCache(pts, normals)
    # A straight skeleton has O(n) events; more means degenerate input going round in circles.
    for _ in range(12 * n + 50):
        lavs = [lav for lav in lavs if _finish_small(lav, now, arcs, rows(lav))]
        if not lavs:
            break
        event = _next_event(lavs, pts, normals, now, rows)
        if event is None:
            raise SkeletonError("no next event: the polygon may self-intersect")
        t, kind, li, i, j, lj = event
        now = max(now, t)
        lav = lavs[li]
        if kind == "merge":
            # A reflex vertex of one wavefront meets an edge of another (a hole's):
            # the two become one.
            other = lavs[lj]
            r = lav[i]
            hit = r.at(now)
            _arc(arcs, r, hit, now)
            e = other[j].right
            n2 = _Vertex(hit.copy(), now, np.zeros(2), r.left, e)
            n1 = _Vertex(hit.copy(), now, np.zeros(2), e, r.right)
            m = len(other)
            merged = [n2, *[other[(j + 1 + q) % m] for q in range(m)], n1,
                      *[lav[(i + 1 + q) % len(lav)] for q in range(len(lav) - 1)]]
            for v in (n1, n2):
                v.velocity = _velocity(normals[v.left], normals[v.right])
            lavs[li] = merged
            del lavs[lj]
            continue
        if kind == "edge":
            a, b = lav[i], lav[(i + 1) % len(lav)]
            point = (a.at(now) + b.at(now)) / 2.0
            _arc(arcs, a, point, now)
            _arc(arcs, b, point, now)
            joined = _Vertex(point, now, np.zeros(2), a.left, b.right)
            if len(lav) > 3:
                joined.velocity = _velocity(normals[joined.left], normals[joined.right])
            if (i + 1) % len(lav) == 0:  # b is lav[0]
                lav = [joined, *lav[1:i]]
            else:
                lav = [*lav[:i], joined, *lav[i + 2:]]
            lavs[li] = lav
        else:
            r = lav[i]
            x_index = j
            hit = r.at(now)
            _arc(arcs, r, hit, now)
            e = lav[x_index].right
            n1 = _Vertex(hit.copy(), now, np.zeros(2), e, r.right)
            n2 = _Vertex(hit.copy(), now, np.zeros(2), r.left, e)
            m = len(lav)
            # LAV 1: n1, the vertices after r up to x; LAV 2: n2, those after x up to before r.
            first, second = [n1], [n2]
            k = (i + 1) % m
            while True:
                first.append(lav[k])
                if k == x_index:
                    break
                k = (k + 1) % m
            k = (x_index + 1) % m
            while k != i:
                second.append(lav[k])
                k = (k + 1) % m
            for part, v in ((first, n1), (second, n2)):
                if len(part) > 2:
                    v.velocity = _velocity(normals[v.left], normals[v.right])
            lavs[li] = first
            lavs.append(second)
    else:
        raise SkeletonError("too many events")
    return rings, arcs


class _RowCache:
    """Each wavefront's vertices as plain floats ``(x0, y0, vx, vy, left, right)``, with
    (x0, y0) the position at t = 0 on the vertex's current path.

    Wavefront lists are never changed in place (events build new ones), so a list's
    rows stay valid while it lives; the list is kept referenced so its id is not reused.
    It also holds the polygon's points and edge normals as plain lists, made once per
    skeleton rather than at every event.
    """

    def __init__(self, pts: np.ndarray | None = None, normals: np.ndarray | None = None) -> None:
        self._rows: dict[int, tuple[list, list]] = {}
        self.pts = pts.tolist() if pts is not None else None
        self.normals = normals.tolist() if normals is not None else None

    def __call__(self, lav: list[_Vertex]) -> list[tuple]:
        found = self._rows.get(id(lav))
        if found is not None and found[0] is lav:
            return found[1]
        out = []
        for v in lav:
            vx, vy = float(v.velocity[0]), float(v.velocity[1])
            out.append((float(v.origin[0]) - vx * v.t0, float(v.origin[1]) - vy * v.t0, vx, vy, v.left, v.right))
        self._rows[id(lav)] = (lav, out)
        return out


def _arc(arcs: list[Arc], v: _Vertex, point, t: float) -> None:
    ox, oy = float(v.origin[0]), float(v.origin[1])
    px, py = float(point[0]), float(point[1])
    if math.hypot(px - ox, py - oy) > 1e-9 or t - v.t0 > 1e-9:
        arcs.append(Arc((ox, oy), v.t0, (px, py), t, v.left, v.right))


def _finish_small(lav: list[_Vertex], now: float, arcs: list[Arc], rows: list[tuple] | None = None) -> bool:
    """Close a wavefront that has no area left (two vertices, or all on one line).

    Returns whether the wavefront still moves. A flat wavefront is a ridge: each
    stretch of it lies between the face of an edge seen from one side and the face
    of an edge seen from the other. Plain floats throughout: it runs after every event.
    """
    m = len(lav)
    if m < 2:
        return False
    if rows is None:
        rows = _RowCache()(lav)
    pos = [(x0 + vx * now, y0 + vy * now) for x0, y0, vx, vy, _, _ in rows]
    if m >= 3:
        # Cheap test first: a wavefront that still encloses area moves on.
        area = 0.5 * sum(pos[i][0] * pos[(i + 1) % m][1] - pos[i][1] * pos[(i + 1) % m][0] for i in range(m))
        xs, ys = [q[0] for q in pos], [q[1] for q in pos]
        extent = max(max(xs) - min(xs), max(ys) - min(ys))
        if abs(area) > 1e-7 * max(extent, 1.0):
            return True
        far, i, j = -1.0, 0, 0
        for a in range(m):
            for b in range(m):
                d = math.hypot(pos[a][0] - pos[b][0], pos[a][1] - pos[b][1])
                if d > far:
                    far, i, j = d, a, b
        sx, sy = pos[i][0] - pos[j][0], pos[i][1] - pos[j][1]
    else:
        sx, sy = pos[1][0] - pos[0][0], pos[1][1] - pos[0][1]
    length = math.hypot(sx, sy)
    ux, uy = (sx / length, sy / length) if length > 1e-12 else (1.0, 0.0)
    bx, by = pos[0]
    if m >= 3 and max(abs((x - bx) * uy - (y - by) * ux) for x, y in pos) > 1e-7:
        return True
    for v, p in zip(lav, pos):  # vertices created at ``now`` are already where they stop
        if now - v.t0 > 1e-12:
            _arc(arcs, v, p, now)
    coord = [(x - bx) * ux + (y - by) * uy for x, y in pos]
    forward, backward = [], []
    for i in range(m):
        a, b, e = coord[i], coord[(i + 1) % m], lav[i].right
        if b > a + 1e-9:
            forward.append((a, b, e))
        elif a > b + 1e-9:
            backward.append((b, a, e))
    cuts = sorted({round(c, 9) for c in coord})
    exact = {round(c, 9): pos[i] for i, c in enumerate(coord)}
    for c0, c1 in zip(cuts, cuts[1:]):
        mid = (c0 + c1) / 2
        f = next((e for a, b, e in forward if a - 1e-9 <= mid <= b + 1e-9), None)
        g = next((e for a, b, e in backward if a - 1e-9 <= mid <= b + 1e-9), None)
        if f is not None and g is not None:
            arcs.append(Arc(exact[c0], now, exact[c1], now, f, g))
    return False


#: Wavefronts with more vertices than this use the vectorised event search. Measured per
#: skeleton of a random star polygon: at 28 vertices the plain-float loop takes 2.3 ms and
#: numpy 4.2 ms; at 100 vertices the loop takes 46 ms and numpy 38 ms.
VECTOR_FROM = 80


def _next_event(lavs, pts, normals, now, rows=None):
    if sum(len(lav) for lav in lavs) > VECTOR_FROM:
        return _next_event_vectorised(lavs, pts, normals, now)
    return _next_event_scalar(lavs, pts, normals, now, rows)


def _next_event_vectorised(lavs, pts, normals, now):
    """:func:`_next_event_scalar` in numpy: the same events, in the same order of preference."""
    verts = [v for lav in lavs for v in lav]
    n = len(verts)
    lav_of = np.concatenate([np.full(len(lav), li) for li, lav in enumerate(lavs)])
    pos_in = np.concatenate([np.arange(len(lav)) for lav in lavs])
    starts = np.concatenate([[0], np.cumsum([len(lav) for lav in lavs])])
    nxt = np.arange(1, n + 1)
    nxt[starts[1:] - 1] = starts[:-1]
    base = np.array([v.origin - v.velocity * v.t0 for v in verts])
    vel = np.array([v.velocity for v in verts])
    right = np.array([v.right for v in verts])
    left = np.array([v.left for v in verts])
    candidates = []  # (t, order key, event)
    # Edge events: each vertex with the next one.
    dirv = np.column_stack([normals[right, 1], -normals[right, 0]])
    c = base[nxt] - base
    w = vel[nxt] - vel
    wd = np.einsum("ij,ij->i", w, dirv)
    now_len = np.einsum("ij,ij->i", c + w * now, dirv)
    gone = now_len <= 1e-9
    with np.errstate(divide="ignore", invalid="ignore"):
        t_edge = np.where(wd < -EPS, -np.einsum("ij,ij->i", c, dirv) / wd, np.inf)
    t_edge = np.where(gone, now, t_edge)
    ok = gone | ((wd < -EPS) & (t_edge >= now - 1e-9))
    t_edge = np.where(ok, np.maximum(t_edge, now), np.inf)
    t_split = None
    # Split and merge events: each reflex vertex against every edge not its own.
    na, nb = normals[left], normals[right]
    reflex = np.flatnonzero(na[:, 0] * nb[:, 1] - na[:, 1] * nb[:, 0] < -EPS)
    if len(reflex):
        ne = normals[right]  # edge k starts at vertex k
        denom = 1.0 - vel[reflex] @ ne.T  # (R, E)
        num = np.einsum("rd,ed->re", base[reflex], ne) - np.einsum("ed,ed->e", pts[right], ne)[None, :]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(denom > EPS, num / denom, np.inf)
        with np.errstate(invalid="ignore"):  # rows with no hit (t = inf) give NaN, filtered below
            hit = base[reflex][:, None, :] + vel[reflex][:, None, :] * t[:, :, None]
            xa = base[None, :, :] + vel[None, :, :] * t[:, :, None]
            ya = base[nxt][None, :, :] + vel[nxt][None, :, :] * t[:, :, None]
            edge_dir = np.column_stack([ne[:, 1], -ne[:, 0]])[None, :, :]
            length = np.einsum("red,red->re", ya - xa, np.broadcast_to(edge_dir, xa.shape))
            along = np.einsum("red,red->re", hit - xa, np.broadcast_to(edge_dir, xa.shape))
        own = (np.arange(n)[None, :] == reflex[:, None]) | (nxt[None, :] == reflex[:, None])
        with np.errstate(invalid="ignore"):
            valid = (np.isfinite(t) & (t >= now - 1e-9) & ~own & (along >= -1e-9) & (along <= length + 1e-9)
                     & (length > 1e-9))
        t_split = np.where(valid, np.maximum(t, now), np.inf)
    # Only the events at the earliest time compete on the order of preference.
    tmin = float(t_edge.min()) if n else np.inf
    if t_split is not None and t_split.size:
        tmin = min(tmin, float(t_split.min()))
    if not np.isfinite(tmin):
        return None
    for i in np.flatnonzero(t_edge <= tmin + 1e-12):
        candidates.append((float(t_edge[i]), (int(lav_of[i]), 0, int(pos_in[i]), 0, 0),
                           ("edge", int(lav_of[i]), int(pos_in[i]), None, None)))
    if t_split is not None:
        for ri, k in zip(*np.nonzero(t_split <= tmin + 1e-12)):
            r = reflex[ri]
            li, lj = int(lav_of[r]), int(lav_of[k])
            kind = "split" if li == lj else "merge"
            candidates.append((float(t_split[ri, k]), (li, 1, int(pos_in[r]), lj, int(pos_in[k])),
                               (kind, li, int(pos_in[r]), int(pos_in[k]), lj)))
    if not candidates:
        return None
    tmin = min(cand[0] for cand in candidates)
    t_best, _, event = min((cand for cand in candidates if cand[0] <= tmin + 1e-12), key=lambda cand: cand[1])
    kind, li, i, j, lj = event
    return (t_best, kind, li, i, j, lj)


def _next_event_scalar(lavs, pts, normals, now, rows=None):
    """The earliest event, in plain Python floats: for the few vertices of a building
    footprint this is several times faster than numpy calls on 2-vectors."""
    rows = rows if rows is not None and rows.normals is not None else _RowCache(pts, normals)
    nrm, P = rows.normals, rows.pts
    state = [rows(lav) for lav in lavs]
    # Per wavefront edge (from vertex k to k + 1): its normal, the offset of its line at
    # t = 0, and both end vertices, so the split search below touches only floats.
    tables = []
    for lav_rows in state:
        m = len(lav_rows)
        table = []
        for k in range(m):
            xx, xy, xvx, xvy, _, e = lav_rows[k]
            yx, yy, yvx, yvy, _, _ = lav_rows[(k + 1) % m]
            nex, ney = nrm[e]
            px, py = P[e]
            table.append((nex, ney, px * nex + py * ney, xx, xy, xvx, xvy, yx, yy, yvx, yvy))
        tables.append(table)
    best = None
    best_t = float("inf")
    low = now - 1e-9
    for li, lav_rows in enumerate(state):
        m = len(lav_rows)
        table = tables[li]
        for i in range(m):
            nex, ney, _, ax, ay, avx, avy, bx, by, bvx, bvy = table[i]
            dx, dy = ney, -nex  # the edge's direction
            cx, cy = bx - ax, by - ay
            wx, wy = bvx - avx, bvy - avy
            if (cx + wx * now) * dx + (cy + wy * now) * dy <= 1e-9:
                # Already of no length (several events at one instant): collapse it now.
                if best is None or now < best_t - 1e-12:
                    best, best_t = (now, "edge", li, i, None, None), now
                continue
            wd = wx * dx + wy * dy
            if wd < -EPS:
                t = -(cx * dx + cy * dy) / wd
                if t >= now - 1e-9 and (best is None or t < best_t - 1e-12):
                    best_t = max(t, now)
                    best = (best_t, "edge", li, i, None, None)
        # Then this wavefront's splits (in this order, ties go as the vectorised search sends them).
        for i in range(m):
            rx, ry, rvx, rvy, rl, rr = lav_rows[i]
            na, nb = nrm[rl], nrm[rr]
            if na[0] * nb[1] - na[1] * nb[0] >= -EPS:
                continue  # not a reflex vertex
            for lj, target in enumerate(tables):
                mt = len(target)
                own = lj == li
                for k in range(mt):
                    if own and (k == i or (k + 1) % mt == i):
                        continue
                    nex, ney, pd, xx, xy, xvx, xvy, yx, yy, yvx, yvy = target[k]
                    denom = 1.0 - (rvx * nex + rvy * ney)
                    if denom <= EPS:
                        continue
                    t = (rx * nex + ry * ney - pd) / denom
                    if t < low or (best is not None and t >= best_t - 1e-12):
                        continue
                    hx, hy = rx + rvx * t, ry + rvy * t
                    ax_, ay_ = xx + xvx * t, xy + xvy * t
                    length = (yx + yvx * t - ax_) * ney - (yy + yvy * t - ay_) * nex
                    along = (hx - ax_) * ney - (hy - ay_) * nex
                    if -1e-9 <= along <= length + 1e-9 and length > 1e-9:
                        best_t = max(t, now)
                        best = (best_t, "split" if own else "merge", li, i, k, lj)
    return best


def edges_of(rings: list[np.ndarray]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(start, end) of every edge, numbered as :func:`straight_skeleton` numbers them."""
    return [(ring[i], ring[(i + 1) % len(ring)]) for ring in rings for i in range(len(ring))]


Face = list[tuple[tuple[float, float], float]]  # a ring of (point, time)


#: Skeleton nodes closer than this are one node (metres, for footprints in metres).
SNAP = 1e-3


def _clusters(xy: np.ndarray, tol: float) -> list[int]:
    """For each point, the index of the first point of its cluster: points closer than
    ``tol`` (in x and in y) are one, transitively."""
    # Arcs share their ends, so most points repeat exactly: one of each goes on.
    first: dict[tuple[float, float], int] = {}
    origin: list[int] = []
    uid = []
    for i, p in enumerate(xy.tolist()):
        u = first.setdefault((p[0], p[1]), len(origin))
        if u == len(origin):
            origin.append(i)
        uid.append(u)
    pts = xy[origin]
    n = len(pts)
    if n > 2048:  # neighbours in a sweep over x, for footprints of thousands of corners
        order = np.argsort(pts[:, 0], kind="stable")
        found = []
        for lag in range(1, n):
            close = pts[order[lag:], 0] - pts[order[:-lag], 0] < tol
            if not close.any():
                break
            i, j = order[:-lag][close], order[lag:][close]
            ok = np.abs(pts[i, 1] - pts[j, 1]) < tol
            found.append(np.column_stack([i[ok], j[ok]]))
        pairs = np.concatenate(found).tolist() if found else []
    elif n > 1:
        near = (np.abs(pts[:, None, 0] - pts[None, :, 0]) < tol) & (np.abs(pts[:, None, 1] - pts[None, :, 1]) < tol)
        pairs = np.argwhere(np.triu(near, 1)).tolist()
    else:
        pairs = []
    roots = list(range(n))

    def root(i: int) -> int:
        while roots[i] != i:
            roots[i] = roots[roots[i]]
            i = roots[i]
        return i

    for i, j in pairs:
        ri, rj = root(i), root(j)
        if ri != rj:
            roots[max(ri, rj)] = min(ri, rj)
    return [origin[root(u)] for u in uid]


def hipped_faces(points: np.ndarray, holes=()) -> tuple[list[np.ndarray], list[Face]]:
    """The cleaned rings and, per edge, its roof face as a ring of (point, time).

    Nodes are matched by position. Near-simultaneous events may end arcs up to about
    a millimetre apart where one node is meant, so positions closer than :data:`SNAP`
    count as one node and take its first position and time (measured on Helsinki's
    buildings: without it 16 of 410 roofs had a face missing a corner its neighbour
    had, and did not close).
    """
    rings, arcs = straight_skeleton(points, holes)
    edges = edges_of(rings)
    # Every node position: the rings' corners first (so they stay exactly as given),
    # then each arc's start and end.
    corners = np.concatenate(rings)
    xy = np.concatenate([corners, np.array([p for arc in arcs for p in (arc.start, arc.end)],
                                           dtype=np.float64).reshape(-1, 2)])
    times = [0.0] * len(corners) + [t for arc in arcs for t in (arc.t_start, arc.t_end)]
    rep = _clusters(xy, SNAP)
    where = xy.tolist()
    faces = []
    # Each arc's ends as node ids once: the face walk below looks them up many times.
    base = len(corners)
    by_edge: dict[int, list[tuple[int, int]]] = {}
    for n, arc in enumerate(arcs):
        item = (rep[base + 2 * n], rep[base + 2 * n + 1])
        if item[0] == item[1]:
            continue  # an arc shorter than SNAP joins a node to itself
        by_edge.setdefault(arc.left, []).append(item)
        if arc.right != arc.left:
            by_edge.setdefault(arc.right, []).append(item)
    starts = np.cumsum([0] + [len(r) for r in rings]).tolist()
    corner_of = []
    for r, ring in enumerate(rings):
        corner_of += [(starts[r] + i, starts[r] + (i + 1) % len(ring)) for i in range(len(ring))]
    for k, (a, b) in enumerate(edges):
        links: dict[int, list[int]] = {}
        for ks, ke in by_edge.get(k, []):
            links.setdefault(ks, []).append(ke)
            links.setdefault(ke, []).append(ks)
        ia, ib = rep[corner_of[k][0]], rep[corner_of[k][1]]
        face = [((float(a[0]), float(a[1])), 0.0), ((float(b[0]), float(b[1])), 0.0)]
        current = ib
        seen = {ia, ib}
        for _ in range(len(arcs) + 2):
            step = next((q for q in links.get(current, []) if q not in seen), None)
            if step is None:
                break
            face.append(((where[step][0], where[step][1]), times[step]))
            seen.add(step)
            current = step
        faces.append(face)
    return rings, faces


def hipped_roof(points: np.ndarray, eave_z: float, *, pitch_deg: float | None = None,
                height: float | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A hipped roof on a simple footprint: (vertices, triangles, outline).

    Give the roof's ``pitch_deg`` or its ``height`` above the eaves (the highest
    ridge). Vertices are shared between faces, and the outline (counter-clockwise)
    sits at ``eave_z``, so the roof closes a wall prism of the same outline.
    """
    import mapbox_earcut

    rings, faces = hipped_faces(points)
    pts = rings[0]
    top = max(t for ring in faces for _, t in ring)
    if height is not None:
        slope = height / top if top > 0 else 0.0
    elif pitch_deg is not None:
        slope = float(np.tan(np.radians(pitch_deg)))
    else:
        raise ValueError("give pitch_deg or height")
    index: dict[tuple[int, int], int] = {}
    verts: list[tuple[float, float, float]] = []

    def vid(p: tuple[float, float], t: float) -> int:
        key = (round(p[0] * 1e6), round(p[1] * 1e6))
        found = index.get(key)
        if found is None:
            found = index[key] = len(verts)
            verts.append((p[0], p[1], eave_z + t * slope))
        return found

    for i in range(len(pts)):  # the outline first, in order
        vid((float(pts[i][0]), float(pts[i][1])), 0.0)
    tris: list[tuple[int, int, int]] = []
    for ring in faces:
        if len(ring) < 3:
            continue
        xy = np.array([p for p, _ in ring], dtype=np.float64)
        ids = [vid(p, t) for p, t in ring]
        local = mapbox_earcut.triangulate_float64(xy - xy[0], np.array([len(xy)], dtype=np.uint32)).reshape(-1, 3)
        for a, b, c in local:
            pa, pb, pc = xy[a], xy[b], xy[c]
            cross = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])
            if abs(cross) < 1e-14:
                continue
            tris.append((ids[a], ids[b], ids[c]) if cross > 0 else (ids[a], ids[c], ids[b]))
    return np.array(verts, dtype=np.float64), np.array(tris, dtype=np.int64), pts
