{image: "plan.pgm", resolution: 1e-2, origin: [0, 0, -3.14], negate: false, occupied_thresh: 0.65, free_thresh: 0, mode: scale}
