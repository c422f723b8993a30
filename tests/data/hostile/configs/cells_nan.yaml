laser: {cells_per_m: .nan}
