"""The Intel Research Lab log's sweeps for the living study's real-data
scripts (intel_check.py, intel_audit.py): each FLASER sweep with its logged
pose, one sweep written as a scans CSV that lrfcal reads, and a script's
Markdown results written and shown."""

import os

LOG = "experiments/data/intel_field.log"
MAP = "experiments/data/intel_map.csv"
SENSOR = "data/sensors/sick_lms200.yaml"


def sweeps():
    """[(ranges, (x, y, theta))] of every FLASER line of LOG, in order."""
    out = []
    for line in open(LOG):
        t = line.split()
        if not t or t[0] != "FLASER":
            continue
        n = int(t[1])
        out.append(([float(x) for x in t[2:2 + n]],
                    tuple(float(x) for x in t[2 + n:5 + n])))
    return out


def write_scans(ranges, path):
    n = len(ranges)
    with open(path, "w") as f:
        f.write("scan,angle_deg,range_m\n")
        for i, r in enumerate(ranges):
            # 81.83 m is the log's no-return value (README, CARMEN logs).
            value = "nan" if r >= 81.8 or r <= 0 else repr(r)
            f.write("0,%.6g,%s\n" % (-90 + i * 180.0 / n, value))


def write_results(lines, out_dir, name):
    """Writes 'lines' to OUT_DIR/NAME and prints them."""
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
