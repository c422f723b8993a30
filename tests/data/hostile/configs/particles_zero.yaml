filter: {particles: 0}
