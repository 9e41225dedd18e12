# negated: white is occupied
image: plan.pgm
resolution: 0.05
origin: [1.5, -2.0, 0.7853981]
negate: 1
occupied_thresh: 0.5
free_thresh: 0.1
mode: trinary
