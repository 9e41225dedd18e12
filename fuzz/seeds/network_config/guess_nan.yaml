map: m.csv
sensors:
  - name: a
    scans: a.csv
    model: sim180
    guess: {x: .nan, y: inf}
