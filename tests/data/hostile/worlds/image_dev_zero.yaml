image: {file: /dev/zero, resolution_m: 0.05, origin: [0, 0]}
