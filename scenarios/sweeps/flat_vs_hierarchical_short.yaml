# Issue 10's results table, the short part: the flat filter against the hierarchical filter
# (paper section 5) on the two one-lap stress scenarios and the quick start's five laps, over
# three seeds (the scenario's own, and 100 and 200 above it). Each run uses the scenario's slam:
# block with the mode set by the variant (the hierarchy's own options at their defaults).
# The long scenarios of the table (long_hall, office_tour, open_hall, symmetric_corridors) are
# in flat_vs_hierarchical.yaml, over ten seeds.
#   dpslam sweep scenarios/sweeps/flat_vs_hierarchical_short.yaml -o out/fvh_short --jobs 2
name: flat_vs_hierarchical_short
scenarios: [../stress_wheel_slip.yaml, ../stress_bump.yaml, ../loop_5laps.yaml]
seeds: {offsets: [0, 100, 200]}
variants:
  flat: {slam: {filter: {mode: flat}}}
  hierarchical: {slam: {filter: {mode: hierarchical}}}
compare: [flat, hierarchical]
threads_per_run: 1
slurm: {time: "02:00:00", mem: 4G}
