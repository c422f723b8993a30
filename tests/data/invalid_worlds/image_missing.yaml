# expect: image.file: cannot read image
image: {file: no_such_image.pgm, resolution_m: 0.05, origin: [0, 0]}
