#!/usr/bin/env python3
"""Writes a 100-sensor network on the asymmetric map for issue 16's timing
target ("100-sensor network (a quarter each of A, B, C, D) < 2 s on 2 cores").

  data/network/make_network100.py build/apps/lrfcal OUT_DIR
  build/apps/lrfcal network --config=OUT_DIR/net.yaml --out=OUT_DIR/r.json --threads=2

Poses uniform in the map's bounds (random.seed(16)), kept when at least 80% of
a sim180 sweep returns; sensor k gets scenario A, B, C, D for k % 4 = 0..3,
its guess the truth plus N(0, 0.5 m) a coordinate and N(0, 5 deg) (inside the
default guess std). OUT_DIR/truth.txt holds each sensor's true pose.
Standard library only.
"""
import csv
import os
import random
import subprocess
import sys

lrfcal, out = os.path.abspath(sys.argv[1]), sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
map_path = os.path.join(here, '..', 'maps', 'asymmetric.csv')
os.makedirs(out, exist_ok=True)
random.seed(16)
lines = ['map: ' + os.path.abspath(map_path), 'method: auto', 'sensors:']
truth = []
k = 0
while k < 100:
    x, y = random.uniform(-2, 99), random.uniform(-2, 21)
    t = random.uniform(-180, 180)
    scans = 's%03d.csv' % k
    done = subprocess.run(
        [lrfcal, 'simulate', '--map=' + map_path, '--pose=%f,%f,%f' % (x, y, t),
         '--sensor=sim180', '--sweeps=1', '--seed=%d' % (k + 1),
         '--out=' + os.path.join(out, scans)], capture_output=True)
    if done.returncode != 0:
        continue
    with open(os.path.join(out, scans)) as f:
        rows = list(csv.DictReader(f))
    returns = sum(1 for r in rows if 0 < float(r['range_m'] or 0) < 79)
    if returns < 0.8 * len(rows):
        continue
    gx, gy = x + random.gauss(0, 0.5), y + random.gauss(0, 0.5)
    gt = t + random.gauss(0, 5)
    guess = ['guess: {x: %.3f, y: %.3f, theta_deg: %.2f}' % (gx, gy, gt),
             'guess: {x: %.3f, y: %.3f}' % (gx, gy),
             'guess: {theta_deg: %.2f}' % gt, ''][k % 4]
    lines += ['  - name: s%03d' % k, '    scans: ' + scans, '    model: sim180']
    if guess:
        lines.append('    ' + guess)
    truth.append('s%03d %f %f %f' % (k, x, y, t))
    k += 1
with open(os.path.join(out, 'net.yaml'), 'w') as f:
    f.write('\n'.join(lines) + '\n')
with open(os.path.join(out, 'truth.txt'), 'w') as f:
    f.write('\n'.join(truth) + '\n')
