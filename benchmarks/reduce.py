"""The Polygon Reductor against generic simplifiers, on the same city meshes in the same run.

    .venv/bin/python benchmarks/reduce.py [--city 10000] [--repeat 3] [--plot docs/img/reduce_volume.png]

Two cities: the default recipe's central Helsinki (OSM buildings with tag-driven roofs)
and a generated city of ``--city`` buildings with mixed roofs (the paper's eight shapes
on rectangles and L shapes, 1-6 storeys). For each, vcm's levels (75, 50 and 25% of the
faces) are measured:

- faces against the target;
- the relative change of the whole city's volume, and the worst single building's;
- footprint IoU per building at 50% (the union of the base faces; median and 5th
  percentile);
- the symmetric Hausdorff distance per building, exact point-to-triangle distances from
  each mesh's vertices and 20 area-sampled points per building (worst and median);
- the share of buildings that are closed solids at every level.

The peers, fast-simplification (the design card's) and meshoptimizer (its Python
wheel), simplify the whole welded city mesh to the same face counts; their volume
change, open edges and time are measured on the same mesh. The times are medians of
``--repeat`` runs, vcm's for its whole record (every level at once) and each peer's for
its three levels one after another. Replaying vcm's records to every level gives the
splits per second. ``--plot`` draws the city volume change against the face share
for vcm and the peers.
"""

from __future__ import annotations

import argparse
import io
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SHARES = (0.75, 0.5, 0.25)
EIGHT = ("flat", "gabled", "cross_gabled", "hipped", "cross_hipped", "pyramidal", "mansard", "shed")


def helsinki():
    from vcm_core.recipe.load import load_recipe
    from vcm_core.registry import Registry
    from vcm_core.run import run_recipe

    registry = Registry()
    recipe = load_recipe(ROOT / "recipes" / "default.yaml", registry, [])
    recipe.outputs.clear()
    scene, _ = run_recipe(recipe, registry, stream=io.StringIO(), tty=False)
    return scene


def generated(count: int, seed: int = 0):
    """``count`` buildings on a grid: rectangles and L shapes, mixed roofs, 1-6 storeys."""
    from vcm_building_creator.component import Roofs
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_core.scene import Scene

    rng = np.random.default_rng(seed)
    side = int(np.ceil(np.sqrt(count)))
    footprints = []
    for i in range(count):
        x0, y0 = (i % side) * 30.0, (i // side) * 30.0
        w, d = rng.uniform(8, 20), rng.uniform(6, 14)
        if rng.random() < 0.4:  # an L
            cut_w, cut_d = w * rng.uniform(0.3, 0.6), d * rng.uniform(0.3, 0.6)
            ring = [[0, 0], [w, 0], [w, d - cut_d], [w - cut_w, d - cut_d], [w - cut_w, d], [0, d]]
        else:
            ring = [[0, 0], [w, 0], [w, d], [0, d]]
        levels = int(rng.integers(1, 7))
        footprints.append({"name": f"b{i}", "points": [[x0 + x, y0 + y] for x, y in ring],
                           "height_m": 3.0 * levels, "levels": levels, "roof_shape": EIGHT[i % len(EIGHT)]})
    scene = Scene(name="generated")
    run_step(Roofs(origin=[60.17, 24.94], footprints=footprints, roof_height_m=3.0), scene,
             StepContext(label="roofs", base_dir=ROOT, tty=False))
    return scene


def city_mesh(scene) -> tuple[np.ndarray, np.ndarray]:
    """The whole city as one welded mesh (exact positions), as a generic simplifier gets it."""
    verts = np.concatenate([p.vertices.astype(np.float64) for n in scene.nodes for p in n.primitives])
    sizes = [len(p.vertices) for n in scene.nodes for p in n.primitives]
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    faces = np.concatenate([p.faces.astype(np.int64) + s for (n, p), s in
                            zip([(n, p) for n in scene.nodes for p in n.primitives], starts)])
    unique, inverse = np.unique(verts, axis=0, return_inverse=True)
    return unique, inverse.reshape(-1)[faces]


def volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    tri = vertices[faces]
    return float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()) / 6.0


def open_edges(faces: np.ndarray) -> int:
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return int((counts != 2).sum())


def prims_mesh(prims) -> tuple[np.ndarray, np.ndarray]:
    verts = np.concatenate([p.vertices.astype(np.float64) for p in prims])
    starts = np.concatenate([[0], np.cumsum([len(p.vertices) for p in prims])[:-1]])
    faces = np.concatenate([p.faces.astype(np.int64) + s for p, s in zip(prims, starts)])
    unique, inverse = np.unique(verts, axis=0, return_inverse=True)
    return unique, inverse.reshape(-1)[faces]


def footprint(vertices: np.ndarray, faces: np.ndarray):
    """The union of the faces on the base that face down, as a shapely polygon."""
    import shapely

    tri = vertices[faces]
    base = vertices[:, 2].min()
    down = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2] < 0
    on_base = (np.abs(tri[:, :, 2] - base) < 1e-3).all(axis=1) & down
    polys = shapely.polygons(tri[on_base][:, :, :2])
    return shapely.union_all(shapely.make_valid(polys))


def iou(a, b) -> float:
    union = a.union(b).area
    return a.intersection(b).area / union if union else 1.0


def point_triangle_distance(points: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Each point's distance to the nearest of the triangles (exact; points x triangles)."""
    p = points[:, None, :]
    a, b, c = tri[None, :, 0], tri[None, :, 1], tri[None, :, 2]
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
    bp, cp = p - b, p - c
    d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
    d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    denom = np.where(np.abs(va + vb + vc) > 1e-30, va + vb + vc, 1e-30)
    v, w = vb / denom, vc / denom
    closest = a + ab * v[..., None] + ac * w[..., None]
    # Outside the triangle: the nearest point of its three edges instead.
    inside = (va >= 0) & (vb >= 0) & (vc >= 0)
    best = np.where(inside, np.linalg.norm(p - closest, axis=-1), np.inf)
    for s, e in ((a, b), (b, c), (c, a)):
        se = e - s
        t = np.clip(((p - s) * se).sum(-1) / np.maximum((se * se).sum(-1), 1e-30), 0, 1)
        best = np.minimum(best, np.linalg.norm(p - (s + se * t[..., None]), axis=-1))
    return best.min(axis=1)


def samples(vertices: np.ndarray, faces: np.ndarray, n: int, rng) -> np.ndarray:
    tri = vertices[faces]
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    pick = rng.choice(len(tri), n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    flip = r1 + r2 > 1
    r1[flip], r2[flip] = 1 - r1[flip], 1 - r2[flip]
    t = tri[pick]
    return np.concatenate([vertices, t[:, 0] + (t[:, 1] - t[:, 0]) * r1[:, None] + (t[:, 2] - t[:, 0]) * r2[:, None]])


def hausdorff(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray], rng) -> float:
    pa, pb = samples(*a, 20, rng), samples(*b, 20, rng)
    return float(max(point_triangle_distance(pa, b[0][b[1]]).max(), point_triangle_distance(pb, a[0][a[1]]).max()))


def vcm_levels(scene, repeat: int):
    from vcm_polygon_reductor.lods import cut_pool
    from vcm_polygon_reductor.reduce import KindOptions, reduce_node

    options = KindOptions(solid=True, building=True)
    times, reduced = [], []
    for _ in range(repeat):
        t = time.perf_counter()
        reduced = [reduce_node(node, options) for node in scene.nodes]
        total = sum(int(r.record.face_ends[-1]) for r in reduced)
        cuts = [cut_pool(reduced, faces=int(round(total * s))) for s in SHARES]
        times.append(time.perf_counter() - t)
    return reduced, cuts, statistics.median(times)


def peer_levels(name: str, vertices: np.ndarray, faces: np.ndarray, repeat: int):
    """A peer's three levels of the city mesh: [(vertices, faces)], and its median time."""
    def run() -> list[tuple[np.ndarray, np.ndarray]]:
        out = []
        for share in SHARES:
            if name == "fast-simplification":
                import fast_simplification

                v, f = fast_simplification.simplify(vertices.astype(np.float32), faces.astype(np.int32),
                                                    target_reduction=1 - share)
                out.append((np.asarray(v, np.float64), np.asarray(f, np.int64)))
            else:
                import meshoptimizer

                indices = faces.astype(np.uint32).reshape(-1)
                dest = np.zeros_like(indices)
                count = meshoptimizer.simplify(dest, indices, vertices.astype(np.float32),
                                               target_index_count=int(len(indices) * share) // 3 * 3,
                                               target_error=1.0)
                out.append((vertices, dest[:count].astype(np.int64).reshape(-1, 3)))
        return out

    times, result = [], []
    for _ in range(repeat):
        t = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - t)
    return result, statistics.median(times)


def replay_rate(reduced, repeat: int) -> float:
    """Splits replayed per second: every record of the city from its coarsest mesh to its
    full one, in one vectorised pass (``record.Batch``, made once beforehand, as a viewer
    holding the city would); the median of ``repeat`` runs."""
    from vcm_polygon_reductor.record import Batch

    batch = Batch([r.record for r in reduced])
    full = np.array([r.record.splits for r in reduced])
    times = []
    for _ in range(max(repeat, 3)):
        t = time.perf_counter()
        batch.replay(full)
        times.append(time.perf_counter() - t)
    return int(full.sum()) / statistics.median(times)


def measure(label: str, scene, repeat: int, plot_rows: dict) -> list[str]:
    from vcm_core.testing.meshes import is_closed

    print(f"{label}: {len(scene.nodes)} buildings, {scene.stats()['triangles']} triangles; vcm ...", file=sys.stderr)
    reduced, cuts, vcm_time = vcm_levels(scene, repeat)
    rng = np.random.default_rng(0)
    total = sum(int(r.record.face_ends[-1]) for r in reduced)
    floor = sum(r.record.base_faces for r in reduced)
    originals = [prims_mesh(n.primitives) for n in scene.nodes]
    volumes0 = np.array([volume(*m) for m in originals])
    rows = [f"**{label}**: {len(scene.nodes)} buildings, {total} triangles (coarsest forms: {floor}, "
            f"{floor / total:.1%}); vcm {vcm_time:.2f} s for the whole record",
            "", "| method | share | faces (target) | city volume | worst building | footprint IoU median / p5 | "
            "Hausdorff worst / median (m) | closed | time |", "|---|---|---|---|---|---|---|---|---|"]
    closed_all = True
    for share, cut in zip(SHARES, cuts):
        levels = [prims_mesh(r.primitives(s)) for r, s in zip(reduced, cut.splits)]
        vols = np.array([volume(*m) for m in levels])
        rel = vols / volumes0 - 1
        worst = int(np.argmax(np.abs(rel)))
        closed = np.mean([is_closed(r.primitives(s)) for r, s in zip(reduced, cut.splits)])
        closed_all &= closed == 1.0
        ious = ""
        if share == 0.5:
            values = np.array([iou(footprint(*a), footprint(*b)) for a, b in zip(originals, levels)])
            ious = f"{np.median(values):.3f} / {np.percentile(values, 5):.3f}"
        picks = rng.choice(len(levels), min(len(levels), 400), replace=False)
        dists = np.array([hausdorff(originals[i], levels[i], rng) for i in picks])
        city = vols.sum() / volumes0.sum() - 1
        rows.append(f"| vcm | {share:.0%} | {cut.faces} ({round(total * share)}) | {city:+.2%} "
                    f"| {rel[worst]:+.1%} ({scene.nodes[worst].name}) | {ious or '-'} | {dists.max():.2f} / "
                    f"{np.median(dists):.2f} | {closed:.1%} | {vcm_time:.2f} s (all) |")
        plot_rows.setdefault((label, "vcm"), []).append((cut.faces / total, vols.sum() / volumes0.sum() - 1))
    vertices, faces = city_mesh(scene)
    v0 = volume(vertices, faces)
    rows.append(f"| input | 100% | {len(faces)} | | | | | {open_edges(faces)} open edges in the welded city mesh "
                f"(buildings that touch share edges) | |")
    for peer in ("fast-simplification", "meshoptimizer"):
        print(f"{label}: {peer} ...", file=sys.stderr)
        try:
            levels, peer_time = peer_levels(peer, vertices, faces, repeat)
        except ImportError as exc:
            rows.append(f"| {peer} | - | not installed ({exc}) | | | | | | |")
            continue
        for share, (v, f) in zip(SHARES, levels):
            rows.append(f"| {peer} | {share:.0%} | {len(f)} ({round(total * share)}) | {volume(v, f) / v0 - 1:+.2%} | "
                        f"- | - | - | {open_edges(f)} open edges | {peer_time:.2f} s (3 levels), "
                        f"vcm/{peer} {vcm_time / peer_time:.0f}x |")
            plot_rows.setdefault((label, peer), []).append((len(f) / len(faces), volume(v, f) / v0 - 1))
    rows += ["", f"Replaying the records: {replay_rate(reduced, repeat) / 1e6:.1f} M splits/s. Closed solids at every "
             f"level: {'all' if closed_all else 'not all'}.", ""]
    return rows


def draw(plot_rows: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len({k[0] for k in plot_rows}), figsize=(11, 4), squeeze=False)
    for ax, label in zip(axes[0], sorted({k[0] for k in plot_rows})):
        for (city, method), points in sorted(plot_rows.items()):
            if city != label:
                continue
            share, change = zip(*points)
            ax.plot([100 * s for s in share], [100 * c for c in change], marker="o", label=method)
        ax.set_title(label)
        ax.set_xlabel("faces kept (%)")
        ax.set_ylabel("city volume change (%)")
        ax.invert_xaxis()
        ax.axhline(0, color="0.6", lw=0.8)
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def picture(scene, path: Path, centre: tuple[float, float] = (130.0, -160.0), radius: float = 60.0) -> None:
    """One block of the city at its four levels, side by side, labelled with their faces."""
    from PIL import Image, ImageDraw, ImageFont

    from vcm_core.builtin.exporters import PngExporter
    from vcm_core.components import run_step
    from vcm_core.context import StepContext
    from vcm_core.scene import Node, Primitive, Scene
    from vcm_polygon_reductor.lods import Lods

    def centre_of(node):
        v = np.concatenate([p.vertices for p in node.primitives])
        return v[:, :2].mean(axis=0)

    block = [n for n in scene.nodes if np.hypot(*(centre_of(n) - centre)) < radius]
    reduced = Scene(name="block", frame=scene.frame, materials=scene.materials, sun=scene.sun)
    reduced.nodes = [Node(n.name, list(n.primitives), dict(n.metadata), n.kind) for n in block]
    run_step(Lods(levels=4), reduced, StepContext(label="lods", base_dir=ROOT, tty=False))
    shown = Scene(name="levels", frame=scene.frame, materials=scene.materials, sun=scene.sun)
    step = 2.3 * radius
    counts = []
    for level in range(4):
        faces = 0
        for node in reduced.nodes:
            prims = node.primitives if level == 0 else node.lods[level - 1][1]
            faces += sum(p.triangle_count for p in prims)
            moved = [Primitive(p.vertices + np.array([level * step - centre[0], -centre[1], 0], p.vertices.dtype),
                               p.faces, p.material, normals=p.normals, uvs=p.uvs) for p in prims]
            shown.add(Node(f"{node.name}_{level}", moved, kind="building"))
        counts.append(faces)
    out = path.with_suffix(".tmp.png")
    exporter = PngExporter(width=2000, height=700, azimuth_deg=160, elevation_deg=35, fov_deg=20)
    exporter.write(shown, out, StepContext(label="png", base_dir=ROOT, tty=False))
    image = Image.open(out).convert("RGB")
    out.unlink()
    draw = ImageDraw.Draw(image)
    font = ImageFont.load_default(size=30)
    for level, faces in enumerate(counts):
        text = f"{100 - 25 * level}%: {faces} triangles"
        draw.text((image.width * (level + 0.5) / 4, 40), text, fill=(20, 20, 20), font=font, anchor="mm")
    image.save(path)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--city", type=int, default=10_000, help="buildings in the generated city (0: none)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each method; the median time is shown")
    parser.add_argument("--plot", type=Path, help="write the volume plot (PNG) here")
    parser.add_argument("--picture", type=Path, help="write a picture of one block at the four levels here")
    args = parser.parse_args()
    plot_rows: dict = {}
    city = helsinki()
    if args.picture:
        picture(city, args.picture)
    rows = measure("Helsinki (default recipe)", city, args.repeat, plot_rows)
    if args.city:
        rows += measure(f"generated city, {args.city} buildings", generated(args.city), args.repeat, plot_rows)
    print("\n".join(rows))
    if args.plot:
        draw(plot_rows, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
