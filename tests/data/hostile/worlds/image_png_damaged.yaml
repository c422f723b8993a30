image: {file: broken.png, resolution_m: 0.05, origin: [0, 0]}
