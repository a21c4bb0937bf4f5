"""Overhead localization speed (ROS-free core), one OpenCV thread, on the issue's render
(camera 2 m up, 4 cm tags 5 cm up, blur 0.5 px, noise 2.5 grey levels) at 1280 x 720
(f = 933 px) and 1920 x 1080 (f = 1400 px).

Tracked rows (the issue's speed goal: per frame on one core, search windows and the periodic
full-frame scans counted in, median <= 8 ms with 4 tags and <= 15 ms with 16, p99 <= 60 ms):
a sequence of frames in which every robot drives at the e-puck2's top speed (0.13 m/s) on a
5 cm circle around its own grid cell, i.e. turning at 2.6 rad/s; the Tracker (tracker.py,
default parameters: a 4-band full-frame scan cycle every 30 frames) processes every frame.
Extra rows: one roster robot is never in view (scan cycles back to back), and scan_bands = 1
(each full-frame scan in one frame). "found" is the share of (frame, robot) pairs measured
in the frame, after the first scan cycle.

(Full-frame rows per corner refinement: benchmarks/localization.py.)

Times: CPU (time.thread_time of the tracking thread) and wall (time.perf_counter) per frame;
rendering is not timed. A loaded machine inflates both (the load average is printed): compare
the rows of one run.

  python benchmarks/localization_tracking.py [--frames N]

benchmarks/run.py's table gets the default rows through tracked_rows.
"""
import argparse
import math
import os
import sys

# One core: OpenBLAS's worker threads (numpy's small matrix products in the renderer and the
# camera model) would otherwise spin on the second core and count in this process's CPU time.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'catkin_ws',
                                'src', 'overhead_localization', 'src'))
from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.pose import RobotTag  # noqa: E402
from overhead_localization.render import RobotView, render  # noqa: E402
from overhead_localization.tracker import Tracker, TrackerParams  # noqa: E402

IDS = [0, 7, 100, 586]
SIZES = ((1280, 720, 933.0), (1920, 1080, 1400.0))
SPEED, RADIUS = 0.13, 0.05          # [m/s], [m]: top speed on a 5 cm circle (2.6 rad/s)


def camera(width, height, f):
    return PinholeCamera.overhead(Intrinsics.centred(width, height, f), 2.0)


def grid(cam, n):
    """n cell centres [m] on a grid over the image, 80 px in from its edges."""
    cols = int(math.ceil(math.sqrt(n * cam.width / cam.height)))
    rows = int(math.ceil(n / cols))
    u = np.linspace(80, cam.width - 81, cols)
    v = np.linspace(80, cam.height - 81, rows)
    uv = np.array([(a, b) for b in v for a in u])[:n]
    return cam.backproject(uv, 0.05)[:, :2]


def robots_at(centres, t, ids):
    w = SPEED / RADIUS
    out = []
    for k, ((cx, cy), tag) in enumerate(zip(centres, ids)):
        a = w * t + k
        out.append(RobotView(tag, cx + RADIUS * math.cos(a), cy + RADIUS * math.sin(a),
                             a + math.pi / 2, 0.05))
    return out


def bench_tracked(size, n_tags, frames, absent=0, **params):
    cam = camera(*size)
    ids = list(range(n_tags))
    centres = grid(cam, n_tags)
    roster = [RobotTag('r%d' % i, i) for i in ids + list(range(500, 500 + absent))]
    tr = Tracker(cam, roster, 0.04, 0.05, params=TrackerParams(**params))
    warm = Tracker(cam, roster, 0.04, 0.05, params=TrackerParams(**params))
    warm.process(0.0, render(cam, robots_at(centres, 0.0, ids), blur_sigma=0.5,
                             noise_sigma=2.5, seed=0))   # first calls: imports, caches
    cpu, wall, found, scans = [], [], 0, 0
    for k in range(frames):
        t = k / 30.0
        img = render(cam, robots_at(centres, t, ids), blur_sigma=0.5, noise_sigma=2.5, seed=k)
        res = tr.process(t, img)
        cpu.append(res.timings['cpu'])
        wall.append(res.timings['total'])
        scans += res.full_scan
        if k >= tr.params.scan_bands:
            found += len(res.detected)
    cpu, wall = 1e3 * np.array(cpu), 1e3 * np.array(wall)
    return (np.median(cpu), np.percentile(cpu, 99), cpu.max(), np.median(wall),
            np.percentile(wall, 99), found / ((frames - tr.params.scan_bands) * n_tags),
            scans / frames)


GOAL_MEDIAN = {4: 8.0, 16: 15.0}     # [ms] per frame, the goals (p99 60 ms for all)
GOAL_P99 = 60.0


def tracked_rows(row, frames=300):
    """The tracked speed rows of benchmarks/run.py's table (CPU time of the tracking thread),
    through row(what, value, unit, conditions, goal='', met=None)."""
    cv2.setNumThreads(1)
    load = os.getloadavg()[0]
    for size in SIZES:
        for n in (4, 16):
            med, p99, mx, wmed, wp99, found, scans = bench_tracked(size, n, frames)
            row('localization: tracked %dp, %d tags' % (size[1], n), '%.1f / %.1f' % (med, p99),
                'ms', 'CPU median / p99 per frame, windows + 4-band scans every 30 frames, 1 '
                'thread; wall %.1f / %.1f; found %.3f; %d frames; load %.1f'
                % (wmed, wp99, found, frames, load),
                '<= %g / %g' % (GOAL_MEDIAN[n], GOAL_P99),
                bool(med <= GOAL_MEDIAN[n] and p99 <= GOAL_P99))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--frames', type=int, default=300, help='tracked frames per row')
    args = ap.parse_args()
    cv2.setNumThreads(1)
    print('opencv %s, 1 thread, load average %s' % (cv2.__version__,
                                                     ' '.join('%.1f' % x for x in os.getloadavg())))
    print('tracked, %d frames a row (ms per frame)' % args.frames)
    print('%-10s %5s %-22s %8s %8s %8s %8s %8s %6s %6s' % (
        'image', 'tags', 'variant', 'cpu med', 'cpu p99', 'cpu max', 'wall med', 'wall p99',
        'found', 'scans'))
    rows = [(size, n, {}, 'default') for size in SIZES for n in (4, 16)]
    rows += [(SIZES[1], 4, dict(absent=1), '1 roster robot absent'),
             (SIZES[1], 16, dict(absent=1), '1 roster robot absent'),
             (SIZES[1], 4, dict(scan_bands=1), 'scan_bands=1'),
             (SIZES[1], 16, dict(scan_bands=1), 'scan_bands=1')]
    for size, n, kw, name in rows:
        r = bench_tracked(size, n, args.frames, **kw)
        print('%-10s %5d %-22s %8.1f %8.1f %8.1f %8.1f %8.1f %6.3f %6.3f' % (
            ('%dx%d' % size[:2], n, name) + r))
        sys.stdout.flush()
    print('load average after: %s' % ' '.join('%.1f' % x for x in os.getloadavg()))


if __name__ == '__main__':
    main()
