laser:
  max_range_m: 1e308
