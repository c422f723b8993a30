image: {file: checker.pgm, resolution_m: 0.01, origin: [0, 0]}
