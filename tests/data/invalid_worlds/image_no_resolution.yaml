# expect: image.resolution_m: is required
image: {file: x.pgm}
