laser:
  sigma: 1
