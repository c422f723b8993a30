# The drift scenarios over ten seeds with 30 and 100 particles (S = 10 P): does a larger
# filter close the long loops better, and at what cost? (Until the hierarchical filter exists,
# the stand-in for flat_vs_hierarchical.yaml, issue 14.)
#   dpslam sweep scenarios/sweeps/particles_30_vs_100.yaml -o out/particles --engine slurm
name: particles_30_vs_100
scenarios: [../long_hall.yaml, ../office_tour.yaml, ../open_hall.yaml,
            ../stress_wheel_slip.yaml, ../stress_bump.yaml]
seeds: {offsets: [0, 100, 200, 300, 400, 500, 600, 700, 800, 900]}
variants:
  p30: {slam: {filter: {particles: 30, samples: 0}}}
  p100: {slam: {filter: {particles: 100, samples: 0}}}
compare: [p30, p100]
threads_per_run: 2
slurm: {time: "04:00:00", mem: 4G}
