#!/usr/bin/env python3
"""Writes a 400 x 300 m campus as a ROS map_server map (PGM + YAML), for the
speed target of issue 16: scenario D on a grid map of that size.

  data/maps/make_campus.py OUT_DIR [--resolution=0.1] [--seed=16]

A fenced site with 24 buildings of random size, each divided into rooms by
interior walls with doorways, and a few free-standing walls; walls one or
two cells thick, as a map made from an occupancy grid has them. Fixed seed:
the same map each time. Written here, not shipped: the PGM is 12 MB.
"""
import os
import random
import sys


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    opts = dict(a[2:].split("=", 1) for a in sys.argv[1:] if a.startswith("--"))
    if len(args) != 1:
        sys.exit(__doc__)
    out = args[0]
    res = float(opts.get("resolution", "0.1"))
    rng = random.Random(int(opts.get("seed", "16")))
    width_m, height_m = 400.0, 300.0
    w, h = int(round(width_m / res)), int(round(height_m / res))
    free, occupied = 254, 0
    img = bytearray([free]) * (w * h)

    def cell(x, y):
        return int(x / res), int(y / res)

    def line(x0, y0, x1, y1, thick=2):
        # Axis-aligned walls only, as buildings are drawn.
        (i0, j0), (i1, j1) = cell(x0, y0), cell(x1, y1)
        for i in range(min(i0, i1), max(i0, i1) + thick):
            for j in range(min(j0, j1), max(j0, j1) + thick):
                if 0 <= i < w and 0 <= j < h:
                    img[(h - 1 - j) * w + i] = occupied

    def wall_with_doors(x0, y0, x1, y1, door=1.2):
        # A wall with a doorway every room or so.
        length = abs(x1 - x0) + abs(y1 - y0)
        n = max(1, int(length / 8.0))
        cuts = sorted(rng.uniform(0.1, 0.9) * length for _ in range(n))
        start = 0.0
        for c in cuts + [length + door]:
            end = min(c, length)
            if end > start:
                if x0 == x1:
                    line(x0, y0 + start, x1, y0 + end)
                else:
                    line(x0 + start, y0, x0 + end, y1)
            start = c + door

    # The fence, with two gates.
    line(1, 1, 399, 1)
    line(1, 299, 399, 299)
    line(1, 1, 1, 299)
    wall_with_doors(399, 1, 399, 299, door=6.0)
    placed = []
    while len(placed) < 24:
        bw, bh = rng.uniform(15, 60), rng.uniform(12, 40)
        bx, by = rng.uniform(8, width_m - bw - 8), rng.uniform(8, height_m - bh - 8)
        if any(bx < px + pw + 6 and px < bx + bw + 6 and by < py + ph + 6
               and py < by + bh + 6 for px, py, pw, ph in placed):
            continue
        placed.append((bx, by, bw, bh))
        wall_with_doors(bx, by, bx + bw, by)
        wall_with_doors(bx, by + bh, bx + bw, by + bh)
        wall_with_doors(bx, by, bx, by + bh)
        wall_with_doors(bx + bw, by, bx + bw, by + bh)
        # Rooms: interior walls across the short side, a corridor's worth
        # of doorways in each.
        x = bx + rng.uniform(5, 9)
        while x < bx + bw - 4:
            wall_with_doors(x, by, x, by + bh)
            x += rng.uniform(5, 9)
    for _ in range(30):  # free-standing walls between the buildings
        x, y = rng.uniform(10, 390), rng.uniform(10, 290)
        if any(px - 2 < x < px + pw + 2 and py - 2 < y < py + ph + 2
               for px, py, pw, ph in placed):
            continue
        if rng.random() < 0.5:
            line(x, y, x + rng.uniform(2, 10), y)
        else:
            line(x, y, x, y + rng.uniform(2, 10))
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "campus.pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h))
        f.write(bytes(img))
    with open(os.path.join(out, "campus.yaml"), "w") as f:
        f.write("image: campus.pgm\nmode: trinary\nresolution: %g\n"
                "origin: [0.0, 0.0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.25\n" % res)
    for i, (px, py, pw, ph) in enumerate(placed[:3]):
        print("building %d: x %.1f..%.1f, y %.1f..%.1f" % (i, px, px + pw, py, py + ph))


if __name__ == "__main__":
    main()
