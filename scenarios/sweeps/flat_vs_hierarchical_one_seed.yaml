# Issue 10's results table, the long part at one seed: the flat filter against the hierarchical
# filter on the four long scenarios of the table, each at its own seed only (for time: open_hall
# alone takes about 11 and 16 CPU minutes). flat_vs_hierarchical.yaml runs ten seeds.
#   dpslam sweep scenarios/sweeps/flat_vs_hierarchical_one_seed.yaml -o out/fvh_one_seed --jobs 2
name: flat_vs_hierarchical_one_seed
scenarios: [../long_hall.yaml, ../office_tour.yaml, ../symmetric_corridors.yaml, ../open_hall.yaml]
seeds: {offsets: [0]}
variants:
  flat: {slam: {filter: {mode: flat}}}
  hierarchical: {slam: {filter: {mode: hierarchical}}}
compare: [flat, hierarchical]
threads_per_run: 1
slurm: {time: "02:00:00", mem: 4G}
