image: {file: huge.png, resolution_m: 0.05, origin: [0, 0]}
