#!/usr/bin/python3
"""An independent reading of map files, without lrfcal: what the held-out
study (run_heldout.py) simulates its scans from.

DXF (ezdxf, Debian's python3-ezdxf): model space only; INSERT and MINSERT
exploded through ezdxf's own Insert.multi_insert() and virtual_entities(),
nested up to 64 deep; MLINE through its virtual_entities(). The entities read
as walls are the plan's curves: LINE, LWPOLYLINE, 2D and 3D POLYLINE (not
polyface or polygon meshes), ARC, CIRCLE, ELLIPSE and SPLINE, each turned
into a path by ezdxf.path.make_path (which applies the entity's OCS /
extrusion; arcs as at least BEZIER_PER_TURN cubic Beziers a turn) and flattened by ezdxf's Path.flattening to chords that stray at
most FLATTEN_TOL_M = 0.01 m from the curve, then projected onto the plan
(z dropped). Entities that are invisible (group 60 = 1), or on a layer that
is off or frozen, are not drawn by a CAD program and are not walls here.
Everything else (TEXT, MTEXT, ATTRIB, ATTDEF, DIMENSION, HATCH, SOLID,
TRACE, 3DFACE, 3DSOLID, meshes, HELIX, POINT, ...) is not a wall. Units:
$INSUNITS (0 or absent: metres) by the table UNIT_M.

ROS map_server map (YAML + PGM/PNG), map_server's rules: keys image,
resolution, origin [x, y, yaw], negate, occupied_thresh, free_thresh, mode
(default trinary). A pixel's shade is the mean of its colour channels (alpha
ignored) over the maximum value; occupancy p = (max - mean) / max, or
mean / max with negate: 1. A cell is occupied when p > occupied_thresh,
free when p < free_thresh, unknown otherwise. The origin is the lower-left
pixel's outer corner: cell (i, j), j counted from the image's bottom row, has
its centre at origin + R(yaw) ((i + 1/2) r, (j + 1/2) r). The "walls" are
the occupied cells themselves; run_heldout.py casts rays against them.
"""

import math
import struct
import sys
import zlib

import numpy as np

FLATTEN_TOL_M = 0.01
# 64 Beziers a turn: 2.7e-4 R / 16^6, 1.6e-11 R (a micrometre at R = 50 km).
BEZIER_PER_TURN = 64
MAX_INSERT_DEPTH = 64

# $INSUNITS code -> metres per drawing unit (DXF reference, HEADER section).
UNIT_M = {
    0: 1.0, 1: 0.0254, 2: 0.3048, 3: 1609.344, 4: 0.001, 5: 0.01, 6: 1.0,
    7: 1000.0, 8: 2.54e-8, 9: 2.54e-5, 10: 0.9144, 11: 1e-10, 12: 1e-9,
    13: 1e-6, 14: 0.1, 15: 10.0, 16: 100.0, 17: 1e9, 18: 1.495978707e11,
    19: 9.4607e15, 20: 3.0857e16, 21: 0.3048006096, 22: 0.0254000508,
    23: 0.9144018288, 24: 1609.347219,
}

WALL_TYPES = {"LINE", "LWPOLYLINE", "POLYLINE", "ARC", "CIRCLE", "ELLIPSE",
              "SPLINE"}


class DxfReading:
    def __init__(self):
        self.segments = np.zeros((0, 4))  # x1, y1, x2, y2 in metres
        self.insunits = None
        self.unit_m = 1.0
        self.acadver = None
        self.msp_counts = {}      # dxftype -> count in model space
        self.wall_counts = {}     # dxftype -> entities read as walls (exploded)
        self.skipped = {}         # reason -> count
        self.loader = "ezdxf.readfile"
        self.error = None


def _layer_hidden(doc, name, cache):
    if name not in cache:
        hidden = False
        try:
            layer = doc.layers.get(name)
            hidden = (not layer.is_on()) or layer.is_frozen()
        except Exception:  # a layer not in the table: drawn
            hidden = False
        cache[name] = hidden
    return cache[name]


def _explode(entity, depth, out, reading):
    t = entity.dxftype()
    if entity.dxf.get("invisible", 0) == 1:  # not drawn, nor what it inserts
        key = "hidden (invisible flag, layer off/frozen)"
        reading.skipped[key] = reading.skipped.get(key, 0) + 1
        return
    if t == "INSERT":
        if depth >= MAX_INSERT_DEPTH:
            reading.skipped["INSERT nested over 64 deep"] = \
                reading.skipped.get("INSERT nested over 64 deep", 0) + 1
            return
        for single in entity.multi_insert():
            for v in single.virtual_entities():
                _explode(v, depth + 1, out, reading)
        return
    if t == "MLINE":
        for v in entity.virtual_entities():
            _explode(v, depth, out, reading)
        return
    out.append(entity)


def read_dxf(path):
    import ezdxf
    import ezdxf.path
    r = DxfReading()
    try:
        doc = ezdxf.readfile(path)
    except Exception as e:  # quirky files: ezdxf's recover mode
        try:
            from ezdxf import recover
            doc, _ = recover.readfile(path)
            r.loader = "ezdxf.recover.readfile (readfile: %s)" % e
        except Exception as e2:
            r.error = "ezdxf cannot read it: %s" % e2
            return r
    r.acadver = doc.dxfversion
    # ezdxf gives a file without $INSUNITS a default header value; read the
    # file's own variable (absent: unitless, metres).
    with open(path, "rb") as f:
        has_insunits = b"$INSUNITS" in f.read()
    r.insunits = doc.header.get("$INSUNITS", None) if has_insunits else None
    # An MLINE style may name a linetype the drawing's table lacks (ezdxf's
    # MLINE.virtual_entities() then refuses); add it, as a CAD program shows
    # it continuous. Only the in-memory document changes.
    for item in doc.mline_styles:
        style = item[1] if isinstance(item, tuple) else item
        for el in style.elements:
            lt = el.linetype
            if lt and lt.upper() not in ("BYLAYER", "BYBLOCK") and lt not in doc.linetypes:
                doc.linetypes.new(lt)
                r.skipped["linetype added for MLINE: " + lt] = 1
    r.unit_m = UNIT_M.get(int(r.insunits or 0), 1.0)
    tol = FLATTEN_TOL_M / r.unit_m
    msp = doc.modelspace()
    layer_cache = {}
    segs = []
    for top in msp:
        t = top.dxftype()
        r.msp_counts[t] = r.msp_counts.get(t, 0) + 1
        leaves = []
        try:
            if top.dxf.get("invisible", 0) == 1 or _layer_hidden(
                    doc, top.dxf.get("layer", "0"), layer_cache):
                r.skipped["hidden (invisible flag, layer off/frozen)"] = \
                    r.skipped.get("hidden (invisible flag, layer off/frozen)", 0) + 1
                continue
            _explode(top, 0, leaves, r)
        except Exception as e:
            key = "%s not exploded: %s" % (t, e)
            r.skipped[key] = r.skipped.get(key, 0) + 1
            continue
        for e in leaves:
            et = e.dxftype()
            if et not in WALL_TYPES:
                r.skipped["not a wall: " + et] = r.skipped.get("not a wall: " + et, 0) + 1
                continue
            if et == "POLYLINE" and not (e.is_2d_polyline or e.is_3d_polyline):
                r.skipped["not a wall: POLYLINE mesh"] = \
                    r.skipped.get("not a wall: POLYLINE mesh", 0) + 1
                continue
            if e.dxf.get("invisible", 0) == 1 or _layer_hidden(
                    doc, e.dxf.get("layer", "0"), layer_cache):
                r.skipped["hidden (invisible flag, layer off/frozen)"] = \
                    r.skipped.get("hidden (invisible flag, layer off/frozen)", 0) + 1
                continue
            try:
                # At least BEZIER_PER_TURN cubic Beziers a full turn of an
                # arc, circle or ellipse: make_path's default, one a quarter
                # turn, strays up to 2.7e-4 R from the circle (13.6 mm at
                # R = 50 m, over FLATTEN_TOL_M), and that stray shrinks as
                # the sixth power of the angle each spans.
                p = ezdxf.path.make_path(e, segments=BEZIER_PER_TURN)
            except Exception as ex:
                key = "%s: no path (%s)" % (et, ex)
                r.skipped[key] = r.skipped.get(key, 0) + 1
                continue
            n_before = len(segs)
            subs = list(p.sub_paths()) if p.has_sub_paths else [p]
            for sp in subs:
                pts = [(v.x, v.y) for v in sp.flattening(distance=tol, segments=16)]
                for (x1, y1), (x2, y2) in zip(pts[:-1], pts[1:]):
                    if math.hypot(x2 - x1, y2 - y1) > 1e-12:
                        segs.append((x1, y1, x2, y2))
            if len(segs) > n_before:
                r.wall_counts[et] = r.wall_counts.get(et, 0) + 1
    if segs:
        r.segments = np.array(segs, dtype=float) * r.unit_m
    return r


# ---------------------------------------------------------------- ROS maps --

class Grid:
    def __init__(self):
        self.occ = None       # bool [rows j (bottom = 0), cols i]
        self.free = None
        self.resolution = None
        self.origin = (0.0, 0.0, 0.0)
        self.meta = {}


def _read_pgm(data):
    # P2 (text) or P5 (binary); comments '#'.
    tokens = []
    pos = 0
    magic = data[:2]
    pos = 2
    while len(tokens) < 3:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while data[pos:pos + 1] not in (b"\n", b"\r", b""):
                pos += 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(int(data[start:pos]))
    w, h, maxval = tokens
    if magic == b"P5":
        pos += 1  # one whitespace byte
        if maxval < 256:
            img = np.frombuffer(data[pos:pos + w * h], dtype=np.uint8)
        else:
            img = np.frombuffer(data[pos:pos + 2 * w * h], dtype=">u2")
        img = img.reshape(h, w).astype(float)
    elif magic == b"P2":
        vals = [int(t) for t in data[pos:].split() if not t.startswith(b"#")]
        img = np.array(vals[:w * h], dtype=float).reshape(h, w)
    else:
        raise ValueError("not a PGM (magic %r)" % magic)
    return img, float(maxval)


def _read_png(path):
    import png  # Debian python3-png
    rd = png.Reader(filename=path)
    w, h, rows, info = rd.asDirect()
    planes = info["planes"]
    arr = np.vstack([np.asarray(r, dtype=float) for r in rows]).reshape(h, w, planes)
    maxval = float(2 ** info["bitdepth"] - 1)
    colour = planes - (1 if info.get("alpha") else 0)
    return arr[:, :, :colour].mean(axis=2), maxval


def read_ros(yaml_path):
    import os
    import yaml
    with open(yaml_path) as f:
        meta = yaml.safe_load(f)
    img_path = os.path.join(os.path.dirname(yaml_path), meta["image"])
    with open(img_path, "rb") as f:
        data = f.read()
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        shade, maxval = _read_png(img_path)
    else:
        shade, maxval = _read_pgm(data)
    negate = int(meta.get("negate", 0))
    p = shade / maxval if negate else (maxval - shade) / maxval
    g = Grid()
    g.meta = meta
    g.resolution = float(meta["resolution"])
    o = meta["origin"]
    g.origin = (float(o[0]), float(o[1]), float(o[2]) if len(o) > 2 else 0.0)
    mode = meta.get("mode", "trinary")
    occ = p > float(meta["occupied_thresh"])
    free = p < float(meta["free_thresh"])
    g.meta["mode_used"] = mode
    g.occ = occ[::-1, :].copy()   # row 0 = the image's bottom row
    g.free = free[::-1, :].copy()
    return g


def grid_cells_as_walls(g):
    """Each occupied cell's four edges, for extent and length figures."""
    j, i = np.nonzero(g.occ)
    return len(i)


if __name__ == "__main__":
    for path in sys.argv[1:]:
        if path.lower().endswith((".yaml", ".yml")):
            g = read_ros(path)
            print("%s: %d x %d cells, %d occupied, %d free, r=%g" % (
                path, g.occ.shape[1], g.occ.shape[0], g.occ.sum(), g.free.sum(),
                g.resolution))
        else:
            r = read_dxf(path)
            if r.error:
                print("%s: %s" % (path, r.error))
                continue
            s = r.segments
            L = np.hypot(s[:, 2] - s[:, 0], s[:, 3] - s[:, 1]).sum() if len(s) else 0
            print("%s: %s $INSUNITS=%s, %d wall segments, %.3f m; model space %s; "
                  "walls from %s; skipped %s" % (path, r.acadver, r.insunits, len(s), L,
                                                 r.msp_counts, r.wall_counts, r.skipped))
