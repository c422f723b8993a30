#!/usr/bin/env python3
"""The step into a hierarchical segment, against the truth (BENCHMARKS.md, issue 10).

For each run folder of `dpslam run` (run.json, trajectory.tum, truth.tum, metrics.json): the
estimated length of the steps from one segment's last processed scan to the next segment's first
(processed scans 40 k - 1 to 40 k, k >= 1), summed, over the true length of the same steps; and
the same ratio for every other step between processed scans ("inside"); and the rms error of
the heading change of the same steps, degrees. A filter that neither shortens nor stretches the
path scores 1.0 on both ratios. The flat filter has no segments: its numbers at the same places
are a control.

    python3 tools/scripts/segment_steps.py OUT/runs/*/*/seed-* [--segment-scans 40]
"""
import argparse
import json
import math
import os
import sys


def poses(path):
    """x, y, yaw of every pose line of a TUM file (t x y z qx qy qz qw)."""
    out = []
    with open(path) as f:
        for line in f:
            if not line.strip() or line.startswith('#'):
                continue
            v = list(map(float, line.split()))
            qx, qy, qz, qw = v[4:8]
            out.append((v[1], v[2], math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))))
    return out


def wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('runs', nargs='+', help='run folders of dpslam run')
    parser.add_argument('--segment-scans', type=int, default=40,
                        help='processed scans per segment (hierarchy.segment_scans)')
    args = parser.parse_args()
    print('run,cpu_s,ate_rmse_m,loop_closure_error_max_m,map_f1,map_ghost_share,'
          'into_segment,inside,into_heading_rms_deg,inside_heading_rms_deg')
    for run in args.runs:
        needed = [os.path.join(run, name) for name in
                  ('run.json', 'metrics.json', 'trajectory.tum', 'truth.tum')]
        missing = [p for p in needed if not os.path.exists(p)]
        if missing:
            print(f'{run}: skipped, no {", ".join(os.path.basename(p) for p in missing)}',
                  file=sys.stderr)
            continue
        with open(needed[0]) as f:
            info = json.load(f)
        with open(needed[1]) as f:
            metrics = json.load(f)
        estimate, truth = poses(needed[2]), poses(needed[3])
        processed = [it['scan'] for it in info['levels'][0]['iterations']]
        est, true = [0.0, 0.0], [0.0, 0.0]  # [into a segment, inside]
        heading_sq, steps = [0.0, 0.0], [0, 0]
        for k in range(1, len(processed)):
            i, j = processed[k - 1], processed[k]
            kind = 0 if k % args.segment_scans == 0 else 1
            est[kind] += math.dist(estimate[i][:2], estimate[j][:2])
            true[kind] += math.dist(truth[i][:2], truth[j][:2])
            turn_error = wrap(wrap(estimate[j][2] - estimate[i][2]) - wrap(truth[j][2] - truth[i][2]))
            heading_sq[kind] += turn_error ** 2
            steps[kind] += 1
        ratio = [f'{e / t:.3f}' if t > 0 else '' for e, t in zip(est, true)]
        ratio += [f'{math.degrees(math.sqrt(q / n)):.3f}' if n > 0 else ''
                  for q, n in zip(heading_sq, steps)]
        loop = metrics.get('loop_closure_error_max_m')
        print(','.join([run, f'{info["cpu_s"]:.0f}', f'{metrics["ate_rmse_m"]:.3f}',
                        f'{loop:.3f}' if loop is not None else '',
                        f'{metrics["map_f1"]:.3f}', f'{metrics["map_ghost_share"]:.3f}'] + ratio))


if __name__ == '__main__':
    main()
