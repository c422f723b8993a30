filter: {threads: 1e9}
