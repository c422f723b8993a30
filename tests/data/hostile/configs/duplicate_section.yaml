laser: {sigma_m: 1}
laser: {sigma_m: 2}
