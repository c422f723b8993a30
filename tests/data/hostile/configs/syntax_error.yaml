laser: {sigma_m: 1
