laser: {cells_per_m: 0}
