# lrfcal network --config=data/network/network.yaml (make network-demo)
#
# Four of the paper's 180-degree LRFs (sim180) fixed on the asymmetric map.
# Paths are relative to this file's folder. The scans were simulated, from
# the repository's top folder, with
#   lrfcal simulate --map=data/maps/asymmetric.csv --pose=75,0,90 --sweeps=3 --seed=1 --out=data/network/paper.csv
#   lrfcal simulate --map=data/maps/asymmetric.csv --pose=6,12,-40 --sweeps=3 --seed=2 --out=data/network/west.csv
#   lrfcal simulate --map=data/maps/asymmetric.csv --pose=40,3,60 --sweeps=3 --seed=3 --out=data/network/middle.csv
#   lrfcal simulate --map=data/maps/asymmetric.csv --pose=50,-50,-90 --sweeps=1 --seed=4 --out=data/network/dead.csv
# so the true poses are (75, 0, 90), (6, 12, -40) and (40, 3, 60); 'dead'
# faces away from every wall and has no valid return at all.
map: ../maps/asymmetric.csv
loss: huber
method: auto
sensors:
  # The paper's sensor and its scenario A guess, 5.5 m and 17 deg off.
  - name: paper
    scans: paper.csv
    model: sim180
    guess: {x: 73.55, y: -5.28, theta_deg: 73}
  # A position known to about a metre, the heading not: scenario B.
  - name: west
    scans: west.csv
    model: ../sensors/sim180.yaml
    guess: {x: 7, y: 11}
  # Nothing known: scenario D (corners, then the global search).
  - name: middle
    scans: middle.csv
    model: sim180
  # Installed near (90, 14), but its window is covered: its sweeps hold no
  # valid return (simulated facing away from every wall). It fails alone,
  # and the others still run.
  - name: dead
    scans: dead.csv
    model: sim180
    guess:
      x: 90
      y: 14
