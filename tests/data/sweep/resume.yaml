# The resume test's sweep: one short scenario x two variants x two seeds (4 runs).
name: resume
scenarios: [tiny_turn.yaml]
seeds: {from: 1, to: 2}
variants:
  p5: {slam: {filter: {particles: 5, samples: 50}}}
  p8: {slam: {filter: {particles: 8, samples: 80}}}
