laser: {sigma_m: [1, 2]}
