#!/bin/bash
# Regenerates experiments/results/heldout.md and heldout.csv from the files in
# experiments/data/heldout/ (issue 15's held-out target).
#   experiments/heldout/run_heldout.sh PATH/TO/build/apps/lrfcal [WORK_DIR]
# Needs Debian's python3-ezdxf, python3-numpy, python3-yaml, python3-png
# (run with /usr/bin/python3). dump_walls (lrfcal's own reading, for the walls
# table) is compiled here against the same build's core/liblrfcal_core.a and
# the headers of the source tree that build came from (BUILD/..).
set -euo pipefail
LRFCAL=$(readlink -f "$1")
WORK=${2:-/tmp/heldout_work}
BUILD=$(dirname "$(dirname "$LRFCAL")")     # build/apps/lrfcal -> build
SRC=$(dirname "$BUILD")
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$WORK"
g++ -std=c++17 -O1 -I"$SRC" -I"$SRC/include" -I/usr/include/eigen3 \
  "$HERE/dump_walls.cc" "$BUILD/core/liblrfcal_core.a" -lglog -lyaml-cpp -lpng \
  -o "$WORK/dump_walls"
shift; shift || true
exec /usr/bin/python3 "$HERE/run_heldout.py" "$LRFCAL" "$WORK/dump_walls" --work="$WORK" "$@"
