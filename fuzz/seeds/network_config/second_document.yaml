map: m.csv
sensors:
  - name: a
    scans: a.csv
    model: sim180
---
map: n.csv
