laser: {beam_stride: 0}
