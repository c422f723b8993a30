laser: {laser_x_m: 1e308}
