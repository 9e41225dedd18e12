#!/usr/bin/env python3
"""lrfcal check on real sweeps (issue 18): a sweep of the Intel Research Lab
log checked against its neighbour's calibration.

For pairs of consecutive sweeps (k, k+1) of experiments/data/intel_field.log,
sweep k is calibrated on experiments/data/intel_map.csv from its logged pose
(scenario A), and sweep k+1 is checked against that report with
`lrfcal check`. The robot moved between the two (3 s apart), so the right
answer is "yes", with a shift equal to the logged move (the log's poses are
SLAM-corrected: a reference good to a few centimetres, not a measurement).
Pairs: the three whose heading changed by under 5 degrees, and 12 more
chosen at random with a fixed seed. Writes experiments/results/living_intel.md.

  experiments/living/intel_check.py build/apps/lrfcal [OUT_DIR]
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

from intel_log import MAP, SENSOR, sweeps, write_results, write_scans


def turn_deg(a, b):
    return math.degrees(math.remainder(b - a, 2 * math.pi))


def main():
    lrfcal = sys.argv[1]
    out_dir = sys.argv[2] if len(sys.argv) > 2 else "experiments/results"
    work = tempfile.mkdtemp(prefix="lrfcal_intel_check_")
    log = sweeps()
    small = [k for k in range(len(log) - 1)
             if abs(turn_deg(log[k][1][2], log[k + 1][1][2])) < 5.0 and
             math.dist(log[k][1][:2], log[k + 1][1][:2]) < 0.3]
    rest = [k for k in range(len(log) - 1) if k not in small]
    random.seed(18)
    chosen = small + sorted(random.sample(rest, 12))
    rows = []
    for k in chosen:
        a, b = "%s/s%d.csv" % (work, k), "%s/s%d.csv" % (work, k + 1)
        write_scans(log[k][0], a)
        write_scans(log[k + 1][0], b)
        x, y, th = log[k][1]
        cal, chk = "%s/cal%d.json" % (work, k), "%s/chk%d.json" % (work, k)
        subprocess.run([lrfcal, "calibrate", "--map=" + MAP, "--scans=" + a,
                        "--sensor=" + SENSOR, "--x=%r" % x, "--y=%r" % y,
                        "--theta_deg=%r" % math.degrees(th), "--out=" + cal],
                       capture_output=True, text=True)
        status = json.load(open(cal))["status"] if os.path.exists(cal) else "-"
        run = subprocess.run([lrfcal, "check", "--map=" + MAP, "--scans=" + b,
                              "--calibration=" + cal, "--out=" + chk],
                             capture_output=True, text=True)
        nx, ny, nth = log[k + 1][1]
        logged = ((nx - x) * 1e3, (ny - y) * 1e3, turn_deg(th, nth))
        if run.returncode != 0:
            rows.append((k, status, logged, None, run.stderr.strip()))
            continue
        rows.append((k, status, logged, json.load(open(chk)), ""))
    lines = [
        "# lrfcal check on real sweeps: the Intel log, each sweep against its "
        "neighbour's calibration",
        "",
        "Written by `experiments/living/intel_check.py build/apps/lrfcal`. "
        "Sweep k of `experiments/data/intel_field.log` is calibrated on "
        "`intel_map.csv` from its logged pose; sweep k+1, 3 s later, is "
        "checked against that report. The robot moved in between, so the "
        "right answer is `yes` with the logged move as the shift (the log's "
        "poses are SLAM-corrected: good to a few centimetres and a degree or "
        "so, not a measurement). The first %d pairs are every pair that "
        "turned by under 5 deg; the rest are chosen at random (seed 18)."
        % len(small),
        "",
        "| k | earlier status | logged move (mm, mm, deg) | moved | shift (mm, mm, deg) "
        "| shift - logged (mm, mm, deg) | beams off the map | why |",
        "|---|---|---|---|---|---|---|---|"]
    counts = {}
    for k, status, logged, j, err in rows:
        lg = "%.0f, %.0f, %.2f" % logged
        if j is None:
            lines.append("| %d | %s | %s | error | | | | %s |" % (k, status, lg, err))
            counts["error"] = counts.get("error", 0) + 1
            continue
        counts[j["moved"]] = counts.get(j["moved"], 0) + 1
        s = j["shift"]
        shift = (s["x_mm"], s["y_mm"], s["theta_deg"])
        diff = ""
        if j["moved"] != "cannot_tell":
            diff = "%.0f, %.0f, %.2f" % tuple(a - b for a, b in zip(shift, logged))
        reason = j["reason"]
        if len(reason) > 110:
            reason = reason[:107] + "..."
        lines.append("| %d | %s | %s | %s | %.0f, %.0f, %.2f | %s | %.0f%% | %s |" % (
            k, status, lg, j["moved"], shift[0], shift[1], shift[2], diff,
            100 * j["changed_fraction"], reason))
    lines += ["", "Answers: " + ", ".join("%s %d" % kv for kv in sorted(counts.items())) + "."]
    write_results(lines, out_dir, "living_intel.md")


if __name__ == "__main__":
    main()
