"""The ``gis.buildings`` generator: footprints from a GIS source, extruded in place."""

from __future__ import annotations

import collections
import warnings
from typing import ClassVar

import numpy as np
import shapely

from vcm_core.components import SceneGenerator
from vcm_core.context import StepContext
from vcm_core.errors import InputError
from vcm_core.geo import GeoFrame, lonlat_centre
from vcm_core.geometry.extrude import Footprints, extrude
from vcm_core.params import Issue, Param, Schema
from vcm_core.scene import ROOF_MATERIAL, WALL_MATERIAL, Node, Scene, merge_by_material
from vcm_gis.attributes import join_table, land_use, year_built
from vcm_gis.features import Feature, Layer
from vcm_gis.heights import HeightRules, resolve
from vcm_gis.readers import read_source
from vcm_gis.repair import from_shapely, repair, to_shapely

JOIN = Schema(
    table=Param("path", help="a .dbf or .csv attribute table", must_exist=True),
    field=Param("str", help="the source's field to join on"),
    table_field=Param("str", None, "the table's field to join on (default: the same name)"),
)


class Buildings(SceneGenerator):
    """Buildings from a shapefile, GeoPackage, GeoJSON or OSM file, at their real positions and heights.

    Footprints are reprojected into the scene's east-north-up frame, checked and
    repaired, and extruded from their base (``min_height``) to their height. OSM
    ``building:part`` volumes replace their outline (Simple 3D Buildings).
    """

    name = "gis.buildings"
    params: ClassVar[Schema] = Schema(
        source=Param("path", help="the GIS file: .shp, .gpkg, .geojson, .osm or .osm.pbf",
                     must_exist=True),
        layer=Param("str", None, "GeoPackage table to read (default: the first building table)"),
        crs=Param("str", None, "the source's CRS when it has none (e.g. EPSG:27700)"),
        id_field=Param("str", None, "attribute naming each building (default: OSM id or record number)"),
        height_field=Param("str", None, "height attribute in metres (default: auto-detected)"),
        levels_field=Param("str", None, "storey-count attribute (default: auto-detected)"),
        min_height_field=Param("str", None, "base-height attribute in metres (default: min_height)"),
        storey_height_m=Param("float", 3.0, "height of one storey", unit="m", min=1.5, max=10.0),
        default_height_m=Param("float", 9.0, "height of a building of unknown type with no height "
                               "or levels", unit="m", min=1.0, max=500.0),
        min_area_m2=Param("float", 1.0, "footprints smaller than this are skipped", unit="m2",
                          min=0.0, max=1000.0),
        building_parts=Param("bool", True, "let building:part volumes replace their outline"),
        join=Param("mapping", None, "join an attribute table on a key", fields=JOIN),
    )

    @classmethod
    def check(cls, options: dict) -> list[Issue]:
        """The source's format from its name, and a shapefile's header and .dbf."""
        from vcm_gis.readers import source_kind
        from vcm_gis.readers.shapefile import check_parts

        try:
            if source_kind(options["source"]) == "shapefile":
                check_parts(options["source"])
        except InputError as exc:
            return [Issue(("source",), str(exc))]
        return []

    def generate(self, scene: Scene, ctx: StepContext) -> None:
        opt = self.options
        # In a tiled run, the tile's own features and its margin's, located through the
        # source's index (a shapefile's .shx) where it has one.
        window = ctx.window
        records = window.records_for(opt["source"]) if window is not None else None
        path = window.file_for(opt["source"]) if window is not None else opt["source"]
        layer = read_source(path, layer=opt["layer"], id_field=opt["id_field"], crs=opt["crs"], records=records)
        layer.path = opt["source"]  # a tile's extract stands in for it: messages name the source
        counts = ctx.counts
        for key, value in layer.counts.items():
            counts[key] += value
        counts["read.features"] += len(layer.features)
        if layer.attribution:
            prior = scene.extras.get("attribution")
            scene.extras["attribution"] = layer.attribution if not prior or prior == layer.attribution \
                else f"{prior}; {layer.attribution}"
        if opt["join"]:
            j = opt["join"]
            matched, rows = join_table(layer.features, j["table"], j["field"], j["table_field"])
            counts["join.matched"] += matched
            if matched < len(layer.features):
                ctx.warn(f"join: {len(layer.features) - matched} of {len(layer.features)} features "
                         f"have no row in {j['table'].name}")
        if scene.frame is None:
            scene.frame = GeoFrame(_data_centre(layer))
        build_nodes(scene, layer, self.options, ctx)


def _data_centre(layer: Layer):
    if not layer.features:
        raise InputError(f"{layer.path}: no building footprints, so the scene has no centre; "
                         "give scene.location")
    outlines = np.concatenate([f.polygons[0][0] for f in layer.features])
    lo, hi = outlines.min(axis=0), outlines.max(axis=0)
    return lonlat_centre(layer.crs, lo[0], lo[1], hi[0], hi[1])


def build_nodes(scene: Scene, layer: Layer, opt: dict, ctx: StepContext) -> None:
    """Heights, reprojection, repair, clipping, S3DB parts, extrusion, nodes."""
    counts: collections.Counter = ctx.counts
    rules = HeightRules(opt["storey_height_m"], opt["default_height_m"], opt["height_field"],
                        opt["levels_field"], opt["min_height_field"])
    prefix = "tag:" if layer.kind == "osm" else "field:"
    progress = ctx.progress(4 + len(layer.features) // 1000, f"{ctx.label} ({layer.path.name})")

    features: list[Feature] = []
    heights = []
    for f in layer.features:
        h = resolve(f.attributes, rules, counts)
        if h is None:
            continue
        if h.height_source.startswith("field:"):
            h.height_source = prefix + h.height_source[6:]
        if h.min_height_source.startswith("field:"):
            h.min_height_source = prefix + h.min_height_source[6:]
        features.append(f)
        heights.append(h)
    progress.advance(1)

    # One reprojection call for every vertex of every feature.
    rings = [r for f in features for poly in f.polygons for r in poly]
    poly_sizes = [len(poly) for f in features for poly in f.polygons]
    feature_of_poly = np.repeat(np.arange(len(features)), [len(f.polygons) for f in features])
    if not rings:
        progress.close()
        counts["buildings"] += 0
        _warn_if_empty(layer, [], opt, ctx)
        return
    coords = np.concatenate(rings)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        e, n = scene.frame.to_local(layer.crs, coords[:, 0], coords[:, 1])
    for w in caught:  # e.g. a datum grid PROJ could not find: the report should say so
        if str(w.message) not in ctx.warnings:
            ctx.warn(str(w.message))
    ring_offsets = np.concatenate([[0], np.cumsum([len(r) for r in rings])])
    fp = Footprints(np.column_stack([e, n]), ring_offsets, np.concatenate([[0], np.cumsum(poly_sizes)]))
    if not np.isfinite(fp.coords).all():
        raise InputError(f"{layer.path}: some coordinates cannot be projected from {layer.crs.name}; "
                         "is the CRS right?")
    progress.advance(1)

    geoms = repair(to_shapely(fp), counts, opt["min_area_m2"])
    keep = np.array([g is not None for g in geoms], dtype=bool)
    geoms_present = np.array([g for g in geoms if g is not None], dtype=object)
    feature_of_poly = feature_of_poly[keep]
    progress.advance(1)

    # Which features survive: at least one footprint left, inside the selected area.
    alive = np.zeros(len(features), dtype=bool)
    alive[feature_of_poly] = True
    # A tile's window has chosen the features already: each is kept whole by the tile
    # that owns it, wherever its outline reaches.
    windowed = ctx.window is not None and ctx.window.records_for(layer.path) is not None
    area = None if windowed else _selection(scene, ctx)
    if area is not None and len(geoms_present):
        hit = shapely.intersects(geoms_present, area)
        inside = np.zeros(len(features), dtype=bool)
        inside[feature_of_poly[hit]] = True
        counts["clipped.outside_area"] += int((alive & ~inside).sum())
        alive &= inside
    if opt["building_parts"]:
        _drop_outlines_with_parts(features, geoms_present, feature_of_poly, alive, counts)
    sel = alive[feature_of_poly]
    geoms_present, feature_of_poly = geoms_present[sel], feature_of_poly[sel]

    footprints = from_shapely(geoms_present)
    # A later step (building_creator.roofs) that builds every building anew from its
    # footprint would throw the extrusion away: a tenth of this step on a city.
    ex = None
    if "building" not in ctx.rebuilt_later:
        bottoms = np.array([heights[i].min_height_m for i in feature_of_poly], dtype=np.float64)
        tops = np.array([heights[i].height_m for i in feature_of_poly], dtype=np.float64)
        ex = extrude(footprints, bottoms, tops)
    else:
        counts["extrusion.left_to_a_later_step"] += len(feature_of_poly)
    progress.advance(1)

    scene.building_materials()
    polys_of_feature: dict[int, list[int]] = collections.defaultdict(list)
    for p, fi in enumerate(feature_of_poly):
        polys_of_feature[int(fi)].append(p)
    step = max(len(polys_of_feature) // max(progress.total - progress.done, 1), 1)
    # Footprint rings kept on each node for later steps (roof builders); plain Python
    # offsets make the 100,000 slices cheap.
    coords, ring_at, poly_at = footprints.coords, footprints.ring_offsets.tolist(), footprints.poly_offsets.tolist()
    for k, fi in enumerate(sorted(polys_of_feature)):
        f, h = features[fi], heights[fi]
        if ex is None:
            node_prims = []
        else:
            prims = [ex.primitives(p, WALL_MATERIAL, ROOF_MATERIAL) for p in polys_of_feature[fi]]
            node_prims = prims[0] if len(prims) == 1 else merge_by_material([q for ps in prims for q in ps])
        scene.add(Node(name=f.id, primitives=node_prims, kind="building",
                       metadata=_metadata(f, h, layer.kind),
                       footprint=[[coords[ring_at[r]:ring_at[r + 1]] for r in range(poly_at[p], poly_at[p + 1])]
                                  for p in polys_of_feature[fi]]))
        if k % step == step - 1:
            progress.advance(1)
    borrowed = 0
    if windowed and polys_of_feature:
        built = scene.nodes[-len(polys_of_feature):]
        owned = ctx.window.owns(layer.path, [features[fi].record for fi in sorted(polys_of_feature)])
        ctx.window.borrowed.extend(node for node, own in zip(built, owned) if not own)
        borrowed = int((~owned).sum())
        counts["buildings.borrowed_from_neighbours"] += borrowed
    counts["buildings"] += len(polys_of_feature) - borrowed
    progress.close()
    if scene.ground is not None:  # a terrain step came first: stand the buildings on it
        from vcm_core.ground import settle

        counts["buildings.set_on_the_ground"] += settle(scene.ground, scene.nodes[-len(polys_of_feature):]
                                                        if polys_of_feature else [])
    _warn_if_empty(layer, [heights[fi] for fi in polys_of_feature], opt, ctx)


def _warn_if_empty(layer: Layer, kept: list, opt: dict, ctx: StepContext) -> None:
    """Count where the kept buildings' heights came from; warn where that hides a problem."""
    for h in kept:
        source = h.height_source
        ctx.count("height_source." + ("type_default" if source.startswith("type_default:") else source))
    if not kept:
        dropped = {k: v for k, v in ctx.counts.items() if k.startswith(("skipped.", "clipped.", "height_rejected."))}
        why = ", ".join(f"{k} {v}" for k, v in sorted(dropped.items())) or "the source holds no footprints"
        ctx.warn(f"{layer.path.name}: no buildings were kept of {len(layer.features)} read ({why})")
    elif all(h.height_source == "default" for h in kept):
        rejected = {k.removeprefix("height_rejected."): v for k, v in ctx.counts.items()
                    if k.startswith("height_rejected.")}
        why = ("the step could not use its heights (" + ", ".join(f"{v} {k}" for k, v in sorted(rejected.items()))
               + ")" if rejected else "the source has no height, levels or building type attribute the step "
               "knows; name one with height_field or levels_field")
        ctx.warn(f"{layer.path.name}: all {len(kept)} buildings got the default height "
                 f"({opt['default_height_m']:g} m): {why}")


def _metadata(f: Feature, h, kind: str) -> dict:
    meta = {"id": f.id, "source": kind, "role": f.role, "height_m": round(h.height_m, 4),
            "height_source": h.height_source, "min_height_m": round(h.min_height_m, 4),
            "min_height_source": h.min_height_source}
    if h.levels is not None:
        meta["levels"] = h.levels
    if h.building_type:
        meta["building_type"] = h.building_type
    year = year_built(f.attributes)
    if year is not None:
        meta["year_built"] = year
    use = land_use(f.attributes)
    if use is not None:
        meta["use"] = use
    meta["attributes"] = f.attributes
    return meta


def _selection(scene: Scene, ctx: StepContext):
    """The area to keep, in local metres: a circle, a box, both, or None."""
    loc = ctx.location
    if loc is None:
        return None
    area = None
    if loc.radius_m is not None:
        area = shapely.Point(0.0, 0.0).buffer(loc.radius_m, quad_segs=64)
    if loc.bbox is not None:
        w, s, e, n = loc.bbox
        lon = np.concatenate([np.linspace(w, e, 33), np.full(33, e), np.linspace(e, w, 33), np.full(33, w)])
        lat = np.concatenate([np.full(33, s), np.linspace(s, n, 33), np.full(33, n), np.linspace(n, s, 33)])
        x, y = scene.frame.lonlat_to_local(lon, lat)
        box = shapely.Polygon(np.column_stack([x, y]))
        area = box if area is None else area.intersection(box)
    return area


def _drop_outlines_with_parts(features, geoms, feature_of_poly, alive, counts) -> None:
    """Simple 3D Buildings: an outline with building:part volumes inside it is not drawn."""
    part_idx = [i for i, fi in enumerate(feature_of_poly) if features[fi].role == "part" and alive[fi]]
    if not part_idx:
        return
    probes = shapely.point_on_surface(geoms[part_idx])
    outline_idx = np.array([i for i, fi in enumerate(feature_of_poly)
                            if features[fi].role == "building" and alive[fi]], dtype=np.int64)
    if not len(outline_idx):
        return
    tree = shapely.STRtree(geoms[outline_idx])
    _, hits = tree.query(probes, predicate="within")
    replaced = {int(feature_of_poly[outline_idx[h]]) for h in hits}
    for fi in replaced:
        alive[fi] = False
    counts["s3db.outlines_replaced_by_parts"] += len(replaced)
