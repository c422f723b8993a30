# The fast set at the three seeds of fast.yaml with the filter's seed 2 instead of 1: the same
# simulated logs under other filter draws (scenarios/README.md, "The other way round").
#   dpslam sweep scenarios/sweeps/fast_filter_seed2.yaml -o out/sweep_fs2 --jobs 2
name: fast_filter_seed2
scenarios: [../tiny_room.yaml, ../loop_1lap.yaml, ../loop_5laps.yaml,
            ../stress_corrupted_scan.yaml, ../stress_people.yaml, ../stress_encoder_spike.yaml,
            ../stress_wheel_slip.yaml, ../stress_bump.yaml]
seeds: {offsets: [0, 100, 200]}
filter_seed: 2
threads_per_run: 1
slurm: {time: "00:30:00", mem: 2G}
