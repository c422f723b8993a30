laser:
  cells_per_m: 1e6
