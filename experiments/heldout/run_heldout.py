#!/usr/bin/python3
"""Issue 15's held-out target: scenario D on scans simulated from an
independent reading of held-out public map files.

For every map in experiments/data/heldout/ (*.dxf, ROS *.yaml):
  1. read it without lrfcal (independent_walls.py: ezdxf, or map_server's
     rules for a ROS map);
  2. read it with lrfcal's own reader (dump_walls, linked against the given
     lrfcal build), for the walls table;
  3. draw K = 5 poses with numpy.random.default_rng(2026) (one generator per
     file), uniformly inside the extent of the independent walls, heading
     uniform in [-180, 180) deg, keeping a pose only when it is in free space
     (a drawing: at least 0.3 m from every wall; a grid: a free cell) and at
     least half of the beams return; at most MAX_DRAWS draws;
  4. simulate SWEEPS sweeps there, in Python: 361 beams over 180 deg (-90 to
     +90 deg, 0.5 deg apart, counter-clockwise, x forward), max range 30 m,
     Gaussian range noise sigma 10 mm; a drawing's beam ends at its first
     wall crossing, a grid's at the boundary of the first occupied cell it
     enters (Amanatides-Woo traversal); no return beyond 30 m -> nan;
  5. run `lrfcal calibrate --map=ORIGINAL --scans=SIM.csv --sensor=MODEL.yaml
     --threads=1 --out=REPORT.json` (scenario D: no guess), one at a time;
  6. judge: right = within 10 cm and 2 deg of the truth; honestly ambiguous =
     status ambiguous with the truth among the pose and the candidates;
     silent wrong = exit 0 and not right.
Writes experiments/results/heldout.md and heldout.csv, and the simulated
scans and reports under the work folder (--work, default /tmp/heldout_work).

usage: run_heldout.py LRFCAL_BINARY DUMP_WALLS_BINARY [--work=DIR]
"""

import glob
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import independent_walls as iw  # noqa: E402

ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "experiments", "data", "heldout")
RESULTS = os.path.join(ROOT, "experiments", "results")
RESULTS_NAME = "heldout"

K = 5
SEED = 2026
MAX_DRAWS = 20000
SWEEPS = 10
N_BEAMS = 361
FOV_DEG = 180.0
MAX_RANGE = 30.0
SIGMA = 0.01
CLEARANCE = 0.3
MIN_RETURN_FRACTION = 0.5
MIN_EXTENT_M = 2.0
MIN_SEGMENTS = 3
TOL_POS = 0.10
TOL_DEG = 2.0
LRFCAL_TIMEOUT_S = 900

BEAM_DEG = -FOV_DEG / 2 + np.arange(N_BEAMS) * (FOV_DEG / (N_BEAMS - 1))

SENSOR_YAML = """\
# The simulated sensor of the held-out study (experiments/heldout/run_heldout.py):
# 361 beams over 180 deg, 0.5 deg apart, max range 30 m, range noise 10 mm (1 sigma),
# ranges written unquantised.
name: heldout_sim361
fov_deg: 180
std_m: 0.01
max_range_m: 30
min_range_m: 0
linear_resolution_m: 0
angular_resolution_deg: 0.5
"""


# ------------------------------------------------------------ geometry --

def seg_lengths(s):
    return np.hypot(s[:, 2] - s[:, 0], s[:, 3] - s[:, 1])


def min_dist(p, s):
    a = s[:, 0:2]
    e = s[:, 2:4] - a
    ee = (e * e).sum(1)
    t = np.clip(((p - a) * e).sum(1) / np.where(ee > 0, ee, 1), 0, 1)
    q = a + e * t[:, None]
    return np.sqrt(((q - p) ** 2).sum(1)).min()


def cast_segments(p, theta, s):
    ang = theta + np.radians(BEAM_DEG)
    d = np.stack([np.cos(ang), np.sin(ang)], 1)            # B x 2
    a = s[:, 0:2]
    e = s[:, 2:4] - a                                        # N x 2
    w = a - p                                                # N x 2
    den = d[:, 0:1] * e[None, :, 1] - d[:, 1:2] * e[None, :, 0]   # B x N
    cw_e = w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]             # N
    cw_d = w[None, :, 0] * d[:, 1:2] - w[None, :, 1] * d[:, 0:1]  # B x N
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cw_e[None, :] / den
        u = cw_d / den
    ok = (np.abs(den) > 1e-12) & (t > 1e-9) & (u >= 0) & (u <= 1)
    t = np.where(ok, t, np.inf)
    return t.min(1)


def cast_grid(p, theta, g):
    """Amanatides-Woo: range to the boundary of the first occupied cell."""
    ox, oy, yaw = g.origin
    r = g.resolution
    c, s_ = math.cos(-yaw), math.sin(-yaw)
    dx, dy = p[0] - ox, p[1] - oy
    gx, gy = (c * dx - s_ * dy) / r, (s_ * dx + c * dy) / r   # cell units
    rows, cols = g.occ.shape
    out = np.full(N_BEAMS, np.inf)
    max_t = MAX_RANGE / r
    for k, bdeg in enumerate(BEAM_DEG):
        a = theta - yaw + math.radians(bdeg)
        vx, vy = math.cos(a), math.sin(a)
        i, j = int(math.floor(gx)), int(math.floor(gy))
        step_i = 1 if vx > 0 else -1
        step_j = 1 if vy > 0 else -1
        tdx = abs(1.0 / vx) if vx != 0 else math.inf
        tdy = abs(1.0 / vy) if vy != 0 else math.inf
        tmx = ((i + 1 - gx) / vx if vx > 0 else (gx - i) / -vx) if vx != 0 else math.inf
        tmy = ((j + 1 - gy) / vy if vy > 0 else (gy - j) / -vy) if vy != 0 else math.inf
        t = 0.0
        while t <= max_t:
            if tmx < tmy:
                i += step_i
                t = tmx
                tmx += tdx
            else:
                j += step_j
                t = tmy
                tmy += tdy
            if not (0 <= i < cols and 0 <= j < rows):
                break
            if g.occ[j, i]:
                out[k] = t * r
                break
    return out


# ---------------------------------------------------------------- study --

def wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


def draw_poses(kind, walls, rng):
    """K poses: (x, y, theta_deg, clean ranges), and the number of draws."""
    if kind == "dxf":
        s = walls
        lo = np.minimum(s[:, 0:2], s[:, 2:4]).min(0)
        hi = np.maximum(s[:, 0:2], s[:, 2:4]).max(0)
    else:
        g = walls
        rows, cols = g.occ.shape
        lo = np.array([0.0, 0.0])
        hi = np.array([cols * g.resolution, rows * g.resolution])
    poses = []
    draws = 0
    while len(poses) < K and draws < MAX_DRAWS:
        draws += 1
        xy = lo + rng.random(2) * (hi - lo)
        th = -180.0 + rng.random() * 360.0
        if kind == "dxf":
            if min_dist(xy, s) < CLEARANCE:
                continue
            rng_clean = cast_segments(xy, math.radians(th), s)
        else:
            i, j = int(xy[0] / g.resolution), int(xy[1] / g.resolution)
            if not g.free[j, i]:
                continue
            ox, oy, yaw = g.origin
            wx = ox + math.cos(yaw) * xy[0] - math.sin(yaw) * xy[1]
            wy = oy + math.sin(yaw) * xy[0] + math.cos(yaw) * xy[1]
            xy = np.array([wx, wy])
            rng_clean = cast_grid(xy, math.radians(th), g)
        if np.mean(rng_clean <= MAX_RANGE) < MIN_RETURN_FRACTION:
            continue
        poses.append((float(xy[0]), float(xy[1]), float(th), rng_clean))
    return poses, draws


def write_scans(path, clean, rng):
    """Writes the sweeps; returns the first sweep's ranges (nan: no return)."""
    lines = ["scan,angle_deg,range_m"]
    first = None
    for sweep in range(SWEEPS):
        noisy = clean + rng.normal(0.0, SIGMA, N_BEAMS)
        if first is None:
            first = np.where(np.isfinite(clean) & (noisy <= MAX_RANGE) & (noisy > 0),
                             noisy, np.nan)
        for a, r0, r in zip(BEAM_DEG, clean, noisy):
            if not np.isfinite(r0) or r > MAX_RANGE or r <= 0:
                lines.append("%d,%.6f,nan" % (sweep, a))
            else:
                lines.append("%d,%.6f,%.5f" % (sweep, a, r))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return first


def lrfcal_walls(dump_walls, path):
    p = subprocess.run([dump_walls, path], capture_output=True, text=True)
    if p.returncode != 0:
        err = [l for l in p.stderr.splitlines() if l.startswith("error:")]
        return None, (err[0][len("error: "):] if err else p.stderr.strip()[:300])
    rows = [list(map(float, l.split(","))) for l in p.stdout.splitlines() if l]
    s = np.array(rows) if rows else np.zeros((0, 4))
    return s, None


def fit_at(kind, walls, pose, measured):
    """How the first sweep fits the independent walls at 'pose': the share of
    beams whose range is within 3 sigma (30 mm) of the ray cast there, over
    the beams that returned."""
    xy = np.array([pose["x"], pose["y"]])
    th = math.radians(pose["theta_deg"])
    pred = cast_segments(xy, th, walls) if kind == "dxf" else cast_grid(xy, th, walls)
    ok = np.isfinite(measured)
    if not ok.any():
        return None
    return float(np.mean(np.abs(pred[ok] - measured[ok]) <= 3 * SIGMA))


def judge(truth, rc, rep):
    tx, ty, tth = truth
    if rc == 2 or rep is None:
        return None, None, "refused (exit %d)" % rc
    pose = rep["pose"]
    e_pos = math.hypot(pose["x"] - tx, pose["y"] - ty)
    e_th = abs(wrap_deg(pose["theta_deg"] - tth))
    right = e_pos <= TOL_POS and e_th <= TOL_DEG
    cands = [pose] + [c["pose"] for c in rep.get("candidates", [])]
    truth_in = any(math.hypot(c["x"] - tx, c["y"] - ty) <= TOL_POS and
                   abs(wrap_deg(c["theta_deg"] - tth)) <= TOL_DEG for c in cands)
    status = rep.get("status")
    if rc == 0:
        verdict = "right" if right else "SILENT WRONG"
    elif status == "ambiguous" and truth_in:
        verdict = "ambiguous-with-truth"
    elif right:
        verdict = "flagged (pose right)"
    else:
        verdict = "flagged"
    return e_pos, e_th, verdict


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    lrfcal = os.path.abspath(sys.argv[1])
    dump_walls = os.path.abspath(sys.argv[2])
    work = "/tmp/heldout_work"
    global DATA, RESULTS_NAME
    for a in sys.argv[3:]:
        if a.startswith("--work="):
            work = a[len("--work="):]
        elif a.startswith("--data="):      # another folder of maps (a self-check)
            DATA = os.path.abspath(a[len("--data="):])
        elif a.startswith("--results="):   # results file stem under experiments/results
            RESULTS_NAME = a[len("--results="):]
    os.makedirs(work, exist_ok=True)
    sensor = os.path.join(work, "heldout_sim361.yaml")
    with open(sensor, "w") as f:
        f.write(SENSOR_YAML)

    files = sorted(glob.glob(os.path.join(DATA, "*.dxf")) +
                   glob.glob(os.path.join(DATA, "*.DXF")) +
                   glob.glob(os.path.join(DATA, "*.yaml")))
    file_rows, run_rows = [], []
    for path in files:
        name = os.path.basename(path)
        kind = "ros" if name.lower().endswith(".yaml") else "dxf"
        fr = {"file": name, "kind": kind}
        if kind == "dxf":
            rd = iw.read_dxf(path)
            fr["acadver"] = rd.acadver
            fr["insunits"] = rd.insunits
            fr["unit_m"] = rd.unit_m
            fr["msp"] = rd.msp_counts
            fr["walls_from"] = rd.wall_counts
            fr["skipped"] = rd.skipped
            fr["ezdxf_error"] = rd.error
            walls = rd.segments
            fr["ez_n"] = len(walls)
            fr["ez_len"] = float(seg_lengths(walls).sum()) if len(walls) else 0.0
            if len(walls):
                ext = (np.maximum(walls[:, 0:2], walls[:, 2:4]).max(0) -
                       np.minimum(walls[:, 0:2], walls[:, 2:4]).min(0))
                fr["extent"] = (float(ext[0]), float(ext[1]))
            else:
                fr["extent"] = (0.0, 0.0)
        else:
            g = iw.read_ros(path)
            walls = g
            fr["ez_n"] = int(g.occ.sum())
            fr["ez_len"] = None
            fr["extent"] = (g.occ.shape[1] * g.resolution, g.occ.shape[0] * g.resolution)
            fr["ezdxf_error"] = None
        ls, lerr = lrfcal_walls(dump_walls, path)
        fr["lrf_n"] = None if ls is None else len(ls)
        fr["lrf_len"] = None if ls is None else float(seg_lengths(ls).sum()) if len(ls) else 0.0
        fr["lrf_error"] = lerr
        # Not building-scale, or nothing read: skipped, with the reason.
        if fr["ezdxf_error"]:
            fr["skip"] = "ezdxf cannot read it"
        elif kind == "dxf" and fr["ez_n"] < MIN_SEGMENTS:
            fr["skip"] = "fewer than %d wall segments in ezdxf's reading" % MIN_SEGMENTS
        elif max(fr["extent"]) < MIN_EXTENT_M:
            fr["skip"] = "extent %.2f x %.2f m: under %g m, not building-scale" % (
                fr["extent"][0], fr["extent"][1], MIN_EXTENT_M)
        else:
            fr["skip"] = None
        if fr["skip"] is None:
            rng = np.random.default_rng(SEED)
            poses, draws = draw_poses(kind, walls, rng)
            fr["draws"] = draws
            fr["poses"] = len(poses)
            if len(poses) < K:
                fr["skip"] = ("only %d of %d poses in free space with half the beams "
                              "returning in %d draws" % (len(poses), K, draws))
            for k, (x, y, th, clean) in enumerate(poses):
                stem = "%s_pose%d" % (os.path.splitext(name)[0], k)
                scans = os.path.join(work, stem + ".csv")
                report = os.path.join(work, stem + ".json")
                first = write_scans(scans, clean, rng)
                if os.path.exists(report):
                    os.remove(report)
                cmd = [lrfcal, "calibrate", "--map=" + path, "--scans=" + scans,
                       "--sensor=" + sensor, "--threads=1", "--out=" + report]
                t0 = time.time()
                try:
                    p = subprocess.run(cmd, capture_output=True, text=True,
                                       timeout=LRFCAL_TIMEOUT_S)
                    rc, err = p.returncode, p.stderr
                except subprocess.TimeoutExpired:
                    rc, err = -1, "timeout after %d s" % LRFCAL_TIMEOUT_S
                wall_s = time.time() - t0
                rep = None
                if os.path.exists(report):
                    with open(report) as f:
                        rep = json.load(f)
                e_pos, e_th, verdict = judge((x, y, th), rc, rep)
                fit_truth = fit_at(kind, walls, {"x": x, "y": y, "theta_deg": th}, first)
                fit_est = fit_at(kind, walls, rep["pose"], first) if rep else None
                errline = ""
                for l in err.splitlines():
                    if "error:" in l:
                        errline = l.split("error:", 1)[1].strip()
                        break
                run_rows.append({
                    "file": name, "k": k, "truth": (x, y, th),
                    "returns": int(np.sum(clean <= MAX_RANGE)),
                    "rc": rc, "status": rep.get("status") if rep else None,
                    "method": rep.get("method") if rep else None,
                    "pose": rep["pose"] if rep else None,
                    "n_cand": len(rep.get("candidates", [])) if rep else None,
                    "e_pos": e_pos, "e_th": e_th, "verdict": verdict,
                    "wall_s": wall_s, "runtime_s": rep.get("runtime_s") if rep else None,
                    "error": errline, "reason": rep.get("reason") if rep else None,
                    "fit_truth": fit_truth, "fit_est": fit_est,
                })
                print("%s pose %d: rc %d %s %s" % (name, k, rc, verdict,
                                                   errline or (rep or {}).get("reason", "")),
                      flush=True)
        file_rows.append(fr)
    write_results(file_rows, run_rows, lrfcal)
    return 0


# The writer of each held-out file, as its contents tell it (README.md there).
WRITERS = {
    "gdal__3d.dxf": "AutoCAD 2018 entities on GDAL's hand-made tables",
    "gdal__3dface.dxf": "hand-written",
    "gdal__LWPOLYLINE-OCS.dxf": "AutoCAD-family entities on GDAL's tables (CRLF)",
    "gdal__additional-entities.dxf": "AutoCAD-family entities on GDAL's tables",
    "gdal__attrib-nested.dxf": "R12 export (unknown program)",
    "gdal__attrib.dxf": "hand-reduced AutoCAD-family",
    "gdal__block-hidden-entities.dxf": "R12 export (unknown program)",
    "gdal__byblock-bylayer-new.dxf": "AutoCAD Map 3D / Civil 3D, saved as R12",
    "gdal__closed_polyline_with_bulge.dxf": "hand-extracted ENTITIES",
    "gdal__frozen-off.dxf": "R12 export (unknown program)",
    "gdal__header_extended.dxf": "AutoCAD 2004-format header, truncated by hand",
    "gdal__insert_only_col_count_zero.dxf": "hand-written",
    "ixmilia__bare.dxf": "hand-written",
    "ixmilia__i.r10.dxf": "a library writer (handles 0)",
    "ixmilia__i.r11.dxf": "a library writer (handles 0)",
    "estateconnect__floorplan.dxf": "ezdxf 1.4.0",
    "olymp__floorplan.dxf": "LibreCAD (dxfrw 0.5.11)",
    "pointcloud2cad__floor_plan.dxf": "dxfwrite",
    "fakebuilding__floor_plan.dxf": "ezdxf 1.4.3",
    "roboutils__map.dxf": "LibreCAD (dxfrw 0.6.3)",
}


def fmt(v, f="%.3f"):
    return "-" if v is None else f % v


def write_results(file_rows, run_rows, lrfcal):
    md = []
    md.append("# Held-out map files: scenario D on independently simulated scans\n")
    md.append("Issue 15's target: \"On held-out public files of the same kinds, scenario D "
              "on scans simulated from an independent reading of each file is right, or "
              "honestly ambiguous, in every case.\" Files, provenance and the rule that chose "
              "them: `experiments/data/heldout/README.md`. Every figure below is written by "
              "the script's run.\n")
    md.append("Command (from the repository root):\n")
    md.append("```\nexperiments/heldout/run_heldout.sh %s\n```\n" % lrfcal)
    md.append("Independent reading: ezdxf %s (model space, INSERT/MINSERT exploded by "
              "ezdxf's virtual_entities, curves flattened by ezdxf.path to chords within "
              "%g m, arcs as at least %d cubic Beziers a turn, invisible entities and entities on off or frozen layers left out; "
              "`independent_walls.py`). Simulation in Python, not `lrfcal simulate`: %d beams "
              "over %g deg, max range %g m, range noise %g mm, %d sweeps a pose, K = %d poses "
              "a file from numpy.random.default_rng(%d) uniformly in the walls' extent, kept "
              "when at least %g m from every wall and at least half the beams return (at most "
              "%d draws). lrfcal: `calibrate --map=FILE --scans=SIM.csv "
              "--sensor=heldout_sim361.yaml --threads=1 --out=R.json`, no guess (scenario D). "
              "Right: within %d cm and %g deg.\n" % (
                  _ezdxf_version(), iw.FLATTEN_TOL_M, iw.BEZIER_PER_TURN, N_BEAMS, FOV_DEG, MAX_RANGE,
                  SIGMA * 1000, SWEEPS, K, SEED, CLEARANCE, MAX_DRAWS, TOL_POS * 100, TOL_DEG))
    md.append("## Files: what each reader reads\n")
    md.append("| file | writer | $ACADVER | $INSUNITS | model space entities | ezdxf walls (segments, m) | "
              "extent (m) | lrfcal walls (segments, m) | lrfcal's reading | study |")
    md.append("|---|---|---|---|---|---|---|---|---|---|")
    for fr in file_rows:
        ents = ", ".join("%s %d" % kv for kv in sorted(fr.get("msp", {}).items()))
        if fr.get("ezdxf_error"):
            ez = "**" + fr["ezdxf_error"] + "**"
        else:
            ez = "%d, %.2f" % (fr["ez_n"], fr["ez_len"] or 0)
        lr = "-" if fr["lrf_n"] is None else "%d, %.2f" % (fr["lrf_n"], fr["lrf_len"])
        lread = "refused: `%s`" % fr["lrf_error"].split("heldout/")[-1] if fr["lrf_error"] else "read"
        study = fr["skip"] and ("skipped: " + fr["skip"]) or "%d poses (%d draws)" % (
            fr.get("poses", 0), fr.get("draws", 0))
        if fr["skip"] and fr.get("poses"):
            study += "; %d run" % fr["poses"]
        md.append("| `%s` | %s | %s | %s | %s | %s | %.3g x %.3g | %s | %s | %s |" % (
            fr["file"], WRITERS.get(fr["file"], "-"), fr.get("acadver") or "-",
            "-" if fr.get("insunits") is None else fr["insunits"], ents or "-", ez,
            fr["extent"][0], fr["extent"][1], lr, lread, study))
    md.append("")
    md.append("## Runs: one row per (file, pose)\n")
    md.append("Fit: the share of the first sweep's returns within 30 mm (3 sigma) of the ray "
              "cast against the independent walls, at the truth and at lrfcal's pose: a wrong "
              "pose that fits as well as the truth is a real look-alike of the drawing.\n")
    md.append("| file | pose | truth x, y (m), theta (deg) | returns | lrfcal pose | error (mm, deg) | "
              "exit | status | method | candidates | fit at truth / at lrfcal's pose | verdict | "
              "wall time (s) |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in run_rows:
        tx, ty, tth = r["truth"]
        pose = r["pose"]
        ps = "-" if pose is None else "%.3f, %.3f, %.2f" % (pose["x"], pose["y"], pose["theta_deg"])
        er = "-" if r["e_pos"] is None else "%.1f, %.3f" % (r["e_pos"] * 1000, r["e_th"])
        v = r["verdict"]
        if r["error"]:
            v += ": `%s`" % r["error"].split("heldout/")[-1]
        fit = "%s / %s" % (fmt(r["fit_truth"], "%.2f"), fmt(r["fit_est"], "%.2f"))
        md.append("| `%s` | %d | %.3f, %.3f, %.2f | %d/%d | %s | %s | %d | %s | %s | %s | %s | %s | %.2f |" % (
            r["file"], r["k"], tx, ty, tth, r["returns"], N_BEAMS, ps, er, r["rc"],
            r["status"] or "-", r["method"] or "-", fmt(r["n_cand"], "%d"), fit, v, r["wall_s"]))
    md.append("")
    m = len(run_rows)
    good = sum(1 for r in run_rows if r["verdict"] in ("right", "ambiguous-with-truth"))
    silent = sum(1 for r in run_rows if r["verdict"] == "SILENT WRONG")
    refused = sum(1 for r in run_rows if r["verdict"].startswith("refused"))
    flagged = sum(1 for r in run_rows if r["verdict"].startswith("flagged"))
    files_run = len({r["file"] for r in run_rows})
    md.append("## Summary\n")
    md.append("**Right or honestly ambiguous in %d of %d runs; silent wrong %d.** "
              "Refused by lrfcal (exit 2) %d, flagged without the truth among the candidates "
              "(or flagged with a right pose) %d; %d files run, %d skipped (reasons above).\n" % (
                  good, m, silent, refused, flagged, files_run,
                  sum(1 for fr in file_rows if fr["skip"] and not fr.get("poses"))))
    reasons = [(r["file"], r["k"], r["reason"]) for r in run_rows
               if r["verdict"] not in ("right",) and r["reason"]]
    if reasons:
        md.append("lrfcal's reason, for every run it did not return as ok:\n")
        for f, k, why in reasons:
            md.append("- `%s` pose %d: %s" % (f, k, why))
        md.append("")
    # What the figures above show, computed from them.
    md.append("## Failures and differences, from the tables above\n")
    md.append("**No ROS map_server map is in the set**: the index this study could read "
              "from returns text only, PNG maps are not stored and binary PGM maps are stored "
              "as a lossy text decoding, and no ASCII PGM map was found "
              "(`experiments/data/heldout/README.md`). The ROS path of the scripts (map_server's "
              "rules, Amanatides-Woo ray casting against occupied cells) ran on no held-out "
              "file.\n")
    refused = []
    for fr in file_rows:
        errs = [r["error"] for r in run_rows if r["file"] == fr["file"] and r["rc"] == 2]
        if errs:
            refused.append(fr)
            if len(refused) == 1:
                md.append("lrfcal refuses (exit 2) files in which ezdxf reads walls (when its own "
                          "map reader read the file, the refusal came later, from calibrate):\n")
            md.append("- `%s` (ezdxf: %d segments, %.2f m; lrfcal's reader: %s): `%s`" % (
                fr["file"], fr["ez_n"], fr["ez_len"],
                "refused" if fr["lrf_error"] else "%d segments, %.2f m" % (fr["lrf_n"], fr["lrf_len"]),
                errs[0].split("heldout/")[-1]))
    if refused:
        md.append("")
    other = [fr for fr in file_rows if fr["lrf_error"] and fr not in refused]
    if other:
        md.append("lrfcal refuses these too; the independent reading skipped them (no walls, walls under 2 m, or ezdxf cannot read the file):\n")
        for fr in other:
            md.append("- `%s`: `%s`" % (fr["file"], fr["lrf_error"].split("heldout/")[-1]))
        md.append("")
    diff = [fr for fr in file_rows if fr["lrf_n"] is not None and fr["ez_len"] is not None
            and not fr.get("ezdxf_error")
            and abs(fr["lrf_len"] - fr["ez_len"]) > 0.01 * max(fr["ez_len"], 1e-9)]
    if diff:
        md.append("The two readings differ by more than 1% of the wall length:\n")
        for fr in diff:
            why = ", ".join("%s %d" % kv for kv in sorted(fr["skipped"].items())
                            if kv[0].startswith("hidden")) or "see the file's quirks"
            md.append("- `%s`: ezdxf %d segments, %.2f m; lrfcal %d segments, %.2f m "
                      "(ezdxf's reading left out: %s)" % (
                          fr["file"], fr["ez_n"], fr["ez_len"], fr["lrf_n"], fr["lrf_len"], why))
        md.append("")
    ezfail = [fr for fr in file_rows if fr.get("ezdxf_error") and fr["lrf_n"]]
    if ezfail:
        md.append("lrfcal reads files that ezdxf refuses:\n")
        for fr in ezfail:
            md.append("- `%s`: lrfcal %d segments, %.2f m; ezdxf: %s" % (
                fr["file"], fr["lrf_n"], fr["lrf_len"], fr["ezdxf_error"]))
        md.append("")
    fl = [r for r in run_rows if r["verdict"] == "flagged" and r["fit_est"] is not None]
    alike = [r for r in fl if r["fit_est"] >= r["fit_truth"] - 0.02]
    md.append("Of the %d runs flagged without the truth among the candidates, %d are real "
              "look-alikes (lrfcal's pose fits the independent walls within 0.02 of the truth's "
              "share of beams: the drawing is ambiguous there, but lrfcal's candidate list "
              "missed the truth): %s; in the other %d, lrfcal's pose fits worse than the truth: "
              "%s.\n" % (
                  len(fl), len(alike),
                  ", ".join("`%s` pose %d" % (r["file"], r["k"]) for r in alike) or "none",
                  len(fl) - len(alike),
                  ", ".join("`%s` pose %d (%.2f against %.2f)" % (
                      r["file"], r["k"], r["fit_est"], r["fit_truth"])
                      for r in fl if r not in alike) or "none"))
    with open(os.path.join(RESULTS, RESULTS_NAME + ".md"), "w") as f:
        f.write("\n".join(md) + "\n")
    with open(os.path.join(RESULTS, RESULTS_NAME + ".csv"), "w") as f:
        f.write("file,pose,truth_x,truth_y,truth_theta_deg,returns,exit,status,method,"
                "x,y,theta_deg,err_mm,err_deg,candidates,fit_truth,fit_lrfcal,verdict,wall_s\n")
        for r in run_rows:
            tx, ty, tth = r["truth"]
            p = r["pose"] or {}
            f.write("%s,%d,%.4f,%.4f,%.3f,%d,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%.3f\n" % (
                r["file"], r["k"], tx, ty, tth, r["returns"], r["rc"], r["status"] or "",
                r["method"] or "", fmt(p.get("x"), "%.4f"), fmt(p.get("y"), "%.4f"),
                fmt(p.get("theta_deg"), "%.3f"),
                fmt(None if r["e_pos"] is None else r["e_pos"] * 1000, "%.1f"),
                fmt(r["e_th"], "%.3f"), fmt(r["n_cand"], "%d"), fmt(r["fit_truth"], "%.3f"),
                fmt(r["fit_est"], "%.3f"), r["verdict"], r["wall_s"]))


def _ezdxf_version():
    import ezdxf
    return ezdxf.__version__


if __name__ == "__main__":
    sys.exit(main())
