filter: {particles: -3}
