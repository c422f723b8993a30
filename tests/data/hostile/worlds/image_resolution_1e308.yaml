image: {file: room.pgm, resolution_m: 1e308, origin: [0, 0]}
