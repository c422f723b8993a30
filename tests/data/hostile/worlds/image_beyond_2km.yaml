image: {file: room.pgm, resolution_m: 10, origin: [1500, 0]}
