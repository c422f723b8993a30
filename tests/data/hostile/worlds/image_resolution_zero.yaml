image: {file: room.pgm, resolution_m: 0, origin: [0, 0]}
