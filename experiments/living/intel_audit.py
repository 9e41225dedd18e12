#!/usr/bin/env python3
"""lrfcal audit on real sweeps (issue 18): the Intel Research Lab map
against 20 of its own sweeps, as a network of 20 sensors.

20 sweeps of experiments/data/intel_field.log, chosen at random with a fixed
seed, are each a sensor of one network (one sweep each, a SICK LMS200,
scenario A from the logged pose), calibrated on experiments/data/intel_map.csv
by `lrfcal network`, then audited with `lrfcal audit --network`:

  1. the map as it is (made from all 910 sweeps: its walls should agree with
     them to within the map's own error);
  2. the same map with one wall, the one the most chosen sweeps have beams
     on, drawn 50 mm off along its normal;
  3. the same map without that wall.

The map is a CSV (a vector map), so it carries no std of its own; each run
is made with --map_std_m 0 (the walls taken as exact) and 0.02 (the
building's walls as the SLAM log places them: a few centimetres).
Writes experiments/results/living_intel_audit.md.

  experiments/living/intel_audit.py build/apps/lrfcal [OUT_DIR]
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

from intel_log import MAP, sweeps, write_results, write_scans
import intel_log

SENSOR = os.path.abspath(intel_log.SENSOR)
SEED = 18
COUNT = 20


def read_walls(path):
    header, walls = [], []
    for line in open(path):
        s = line.strip()
        if not s or s.startswith("#") or s.startswith("x1"):
            header.append(line)
            continue
        walls.append([float(v) for v in s.split(",")])
    return header, walls


def write_walls(header, walls, path):
    with open(path, "w") as f:
        f.writelines(header)
        for w in walls:
            f.write("%r,%r,%r,%r\n" % tuple(w))


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def network(lrfcal, work, name, map_path, chosen, log, map_std):
    config = os.path.join(work, name + ".yaml")
    with open(config, "w") as f:
        f.write("map: %s\nmap_std_m: %g\nsensors:\n" %
                (os.path.abspath(map_path), map_std))
        for k in chosen:
            x, y, th = log[k][1]
            f.write("  - name: k%d\n    scans: %s/s%d.csv\n    model: %s\n"
                    "    guess: {x: %r, y: %r, theta_deg: %r}\n" %
                    (k, work, k, SENSOR, x, y, math.degrees(th)))
    report = os.path.join(work, name + "_network.json")
    r = run([lrfcal, "network", "--config=" + config, "--out=" + report])
    if r.returncode != 0:
        sys.exit("network failed: " + r.stderr)
    audit = os.path.join(work, name + "_audit.json")
    r = run([lrfcal, "audit", "--network=" + report, "--out=" + audit])
    if r.returncode != 0:
        sys.exit("audit failed: " + r.stderr)
    net = json.load(open(report))
    return net, json.load(open(audit)), r.stdout


def summary(net, audit, wall_line):
    ok = sum(1 for s in net["sensors"] if s["status"] == "ok")
    tested = [w for w in audit["walls"] if w["dof"] > 0]
    suspects = [w for w in audit["walls"] if w["suspect"]]
    target = ""
    if wall_line is not None:
        hit = [w for w in audit["walls"] if w["index"] == wall_line]
        if hit and hit[0]["dof"] > 0:
            target = "%+.1f +- %.1f mm, %s" % (
                1e3 * hit[0]["offset_m"], 1e3 * hit[0]["offset_std_m"],
                "suspect" if hit[0]["suspect"] else "not suspect")
        elif hit:
            target = "untested: " + hit[0]["reason"]
        else:
            target = "no beams on its line"
    offsets = sorted(abs(w["offset_m"]) * 1e3 for w in tested)
    median = offsets[len(offsets) // 2] if offsets else float("nan")
    return ok, len(tested), len(suspects), len(audit["phantom_walls"]), \
        len(audit["missing_walls"]), median, \
        1e3 * audit["map_std_estimate_m"], target


def main():
    lrfcal = sys.argv[1]
    out_dir = sys.argv[2] if len(sys.argv) > 2 else "experiments/results"
    work = tempfile.mkdtemp(prefix="lrfcal_intel_audit_")
    log = sweeps()
    random.seed(SEED)
    chosen = sorted(random.sample(range(len(log)), COUNT))
    for k in chosen:
        write_scans(log[k][0], "%s/s%d.csv" % (work, k))
    header, walls = read_walls(MAP)
    # The wall most chosen sweeps have beams on, in the true map's audit.
    net, audit, _ = network(lrfcal, work, "probe", MAP, chosen, log, 0.02)
    tested = [w for w in audit["walls"] if w["dof"] > 0]
    busiest = max(tested, key=lambda w: (w["sensors"], w["beams"]))
    line = busiest["index"]
    # The file's line 'line' is wall number busiest["wall"] of the map.
    i = busiest["wall"]
    x1, y1, x2, y2 = walls[i]
    length = math.hypot(x2 - x1, y2 - y1)
    nx, ny = -(y2 - y1) / length, (x2 - x1) / length
    shifted = [list(w) for w in walls]
    shifted[i] = [x1 + 0.05 * nx, y1 + 0.05 * ny, x2 + 0.05 * nx, y2 + 0.05 * ny]
    write_walls(header, shifted, os.path.join(work, "shifted.csv"))
    write_walls(header, walls[:i] + walls[i + 1:], os.path.join(work, "removed.csv"))
    lines = [
        "# lrfcal audit on real sweeps: the Intel map against 20 of its sweeps",
        "",
        "Written by `experiments/living/intel_audit.py build/apps/lrfcal`. "
        "%d sweeps of `experiments/data/intel_field.log` (chosen at random, "
        "seed %d: %s) are the sensors of one network, each calibrated on the "
        "map from its logged pose (scenario A, one sweep of a SICK LMS200), "
        "then audited (`lrfcal audit --network`, false-alarm rate 1%% for the "
        "run). The wall changed is the one most of these sweeps see: line %d "
        "of `intel_map.csv`, (%.2f, %.2f)-(%.2f, %.2f), %.1f m, seen by %d "
        "sweeps. Shifted, it is drawn 50 mm along its normal, so the audit "
        "should find it at -50 mm." %
        (COUNT, SEED, ", ".join(map(str, chosen)), line, x1, y1, x2, y2,
         length, busiest["sensors"]),
        "",
        "| map | map_std_m | sensors ok | walls tested | suspect | phantom | "
        "missing | median abs offset (mm) | map std the walls show (mm) | the "
        "changed wall |",
        "|---|---|---|---|---|---|---|---|---|---|"]
    outputs = {}
    for name, path, changed in [("as made", MAP, None),
                                ("one wall shifted 50 mm",
                                 os.path.join(work, "shifted.csv"), line),
                                ("one wall removed",
                                 os.path.join(work, "removed.csv"), None)]:
        for map_std in (0.0, 0.02):
            net, audit, out = network(lrfcal, work, "m%d" % len(outputs), path,
                                      chosen, log, map_std)
            outputs[(name, map_std)] = out
            ok, n, s, p, m, med, shown, target = summary(net, audit, changed)
            if name == "one wall removed":
                near = [w for w in audit["missing_walls"]
                        if math.hypot((w["x1"] + w["x2"]) / 2 - (x1 + x2) / 2,
                                      (w["y1"] + w["y2"]) / 2 - (y1 + y2) / 2)
                        < length / 2]
                target = "%d missing wall(s) within half its length of its " \
                    "middle" % len(near)
            lines.append("| %s | %g | %d/%d | %d | %d | %d | %d | %.1f | %.1f | %s |" %
                         (name, map_std, ok, COUNT, n, s, p, m, med, shown,
                          target))
    printed = [l for l in outputs[("as made", 0.02)].strip().splitlines()
               if not l.startswith("  report")]
    lines += ["", "What `lrfcal audit` printed for the map as made, "
              "map_std_m 0.02:", "", "```"] + printed + ["```"]
    write_results(lines, out_dir, "living_intel_audit.md")


if __name__ == "__main__":
    main()
