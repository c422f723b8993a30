# The flat filter against the hierarchical filter (paper section 5; issue 10) on the drift-prone
# scenarios over ten seeds: does modelling the drift of each 40-scan segment close the long
# loops better, and at what cost? Each run uses the scenario's slam: block with the mode set
# by the variant (the hierarchy's own options at their defaults).
#   dpslam sweep scenarios/sweeps/flat_vs_hierarchical.yaml -o out/flat_vs_hierarchical --engine slurm
name: flat_vs_hierarchical
scenarios: [../long_hall.yaml, ../office_tour.yaml, ../open_hall.yaml,
            ../stress_wheel_slip.yaml, ../stress_bump.yaml]
seeds: {offsets: [0, 100, 200, 300, 400, 500, 600, 700, 800, 900]}
variants:
  flat: {slam: {filter: {mode: flat}}}
  hierarchical: {slam: {filter: {mode: hierarchical}}}
compare: [flat, hierarchical]
threads_per_run: 2
slurm: {time: "12:00:00", mem: 6G}
