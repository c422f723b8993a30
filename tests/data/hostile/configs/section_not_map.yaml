laser: 3
