# The small sweep of the tests: two scenarios x two variants x two seeds (8 runs of a few
# seconds each). Used by the Slurm test, the dry-run test and the plan tests.
name: tiny
scenarios: [../../../scenarios/tiny_room.yaml, tiny_turn.yaml]
seeds: [1, 2]
variants:
  p5: {slam: {filter: {particles: 5, samples: 50}}}
  p10: {slam: {filter: {particles: 10, samples: 100}}, expect: {ate_rmse_m: 0.05}}
compare: [p5, p10]
threads_per_run: 1
slurm: {time: "00:05:00", mem: 1G, extra: ["--nice=10"]}
