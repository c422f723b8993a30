# The fast scenarios (label `scenario` in tests/CMakeLists.txt) over three seeds each: the
# scenario's own seed (what `ctest --preset release` runs) and 100 and 200 above it, the seeds
# the bounds in scenarios/README.md were set from.
#   dpslam sweep scenarios/sweeps/fast.yaml -o out/sweep --jobs 2
name: fast
scenarios: [../tiny_room.yaml, ../loop_1lap.yaml, ../loop_5laps.yaml,
            ../stress_corrupted_scan.yaml, ../stress_people.yaml, ../stress_encoder_spike.yaml,
            ../stress_wheel_slip.yaml, ../stress_bump.yaml, ../stranger_pivot.yaml,
            ../stranger_offcentre.yaml]
seeds: {offsets: [0, 100, 200]}
filter_seed: 1            # the filter seed of the scenario runs (the slam default)
threads_per_run: 1
slurm: {time: "00:30:00", mem: 2G}
