map: m.csv
loss: none
method: auto
sensors:
  - name: a
    scans: a.csv
    model: sim180
    guess: {x: 1, y: 2, theta_deg: 540}
    guess_std: [2, 10]
  - name: b
    scans: b.csv
    model: s.yaml
