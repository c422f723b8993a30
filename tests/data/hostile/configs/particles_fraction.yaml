filter: {particles: 2.5}
