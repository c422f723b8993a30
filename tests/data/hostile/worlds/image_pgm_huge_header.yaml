image: {file: huge_dims.pgm, resolution_m: 0.001, origin: [0, 0]}
