filter: {particles: many}
