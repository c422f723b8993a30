# The flat filter against the hierarchical filter (paper section 5; issue 10) on the two drift
# scenarios and the one-lap loop, three seeds each: does modelling the drift of each
# 40-scan segment close the long loops better, and at what cost?
#   dpslam sweep scenarios/sweeps/flat_vs_hierarchical.yaml -o out/flat_vs_hierarchical --jobs 2
name: flat_vs_hierarchical
scenarios: [../loop_1lap.yaml, ../long_hall.yaml, ../open_hall.yaml]
seeds: {offsets: [0, 100, 200]}
variants:
  flat: {slam: {filter: {mode: flat}}}
  hierarchical: {slam: {filter: {mode: hierarchical}}}
compare: [flat, hierarchical]
threads_per_run: 1
slurm: {time: "08:00:00", mem: 4G}
