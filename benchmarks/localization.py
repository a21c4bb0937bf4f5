"""Overhead localization benchmarks (ROS-free core).

Speed: detection + planar poses per frame, 4 tags, one OpenCV thread, at 1280 x 720
(f = 933 px) and 1920 x 1080 (f = 1400 px), camera 2 m up, 4 cm tags 5 cm up, blur 0.5 px,
noise 2.5. CPU time (time.process_time, this process) and wall time per frame, medians over the
frames; rendering is not timed. Full-frame scans only (no search windows). A loaded machine
inflates both: compare the rows of one run.

Accuracy, side by side on the same rendered frames (the issue's render: 1920 x 1080, f = 1400
px, level camera 2 m up, 4 cm tags 5 cm up, blur 0.5 px, noise 2.5 grey levels; 4 robots a
frame at random positions over the whole image, corners included, 45 px from the edges, random
headings): ours (the floor-plane method, pose.py) on each corner source, against the baseline
that apriltag_ros and ar_track_alvar users get (baseline.py: one SOLVEPNP_ITERATIVE solution,
yaw from Euler angles). Corner sources: detect.TagDetector 'lines' (ours, the default),
OpenCV's NONE, SUBPIX, CONTOUR; OpenCV's APRILTAG refinement only in 160 px crops around the
tags of the first frames (it takes seconds per full frame); and the AprilTag C library through
pupil-apriltags (apriltag_lib.py, quad_decimate 2, 1 thread) when it imports.

  python benchmarks/localization.py [--frames N] [--speed-only | --accuracy-only]

benchmarks/run.py --localization prints the same rows in the benchmarks' table.
"""
import math
import os
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'catkin_ws',
                                'src', 'overhead_localization', 'src'))
from overhead_localization import apriltag_lib  # noqa: E402
from overhead_localization.baseline import baseline_pose  # noqa: E402
from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.detect import TagDetector  # noqa: E402
from overhead_localization.pose import Localizer, RobotTag, wrap_angle  # noqa: E402
from overhead_localization.render import RobotView, render  # noqa: E402

IDS = [0, 7, 100, 586]


def bench(width, height, f, refinement, frames):
    cam = PinholeCamera.overhead(Intrinsics.centred(width, height, f), 2.0)
    rng = np.random.default_rng(0)
    half = cam.backproject([[60, 60]], 0.05)[0, :2]
    det = TagDetector(refinement)
    loc = Localizer(cam, [RobotTag('r%d' % i, i) for i in IDS], 0.04, 0.05)
    imgs = []
    for k in range(frames):
        # one robot per quadrant, so that no two overlap
        robots = [RobotView(i, sx * rng.uniform(0.1, 1.0) * -half[0],
                            sy * rng.uniform(0.1, 1.0) * half[1],
                            rng.uniform(-math.pi, math.pi), 0.05)
                  for i, (sx, sy) in zip(IDS, ((1, 1), (-1, 1), (-1, -1), (1, -1)))]
        imgs.append(render(cam, robots, blur_sigma=0.5, noise_sigma=2.5, seed=k))
    loc.locate(det.detect(imgs[0]))                      # warm up
    cpu, wall, found = [], [], 0
    for img in imgs:
        t0, c0 = time.perf_counter(), time.process_time()
        poses, _ = loc.locate(det.detect(img))
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - t0)
        found += len(poses)
    return 1e3 * np.median(cpu), 1e3 * np.median(wall), found / frames


TAG_SIZE, TAG_HEIGHT, BLUR, NOISE = 0.04, 0.05, 0.5, 2.5
MARGIN_PX = 45
CROP_PX = 80                   # half-size of the crops for OpenCV's APRILTAG refinement
GOALS = dict(pos_median=1.0, pos_p99=5.0, head_p95=0.5, head_max=1.5)


def accuracy_frames(frames, seed=0):
    """[(image, [RobotView])]: the issue's render, 4 robots a frame at random image positions
    (corners included, MARGIN_PX from the edges), at least 9 cm apart, random headings."""
    cam = PinholeCamera.overhead(Intrinsics.centred(1920, 1080, 1400.0), 2.0)
    rng = np.random.default_rng(seed)
    out = []
    for k in range(frames):
        xy = []
        while len(xy) < len(IDS):
            uv = rng.uniform([MARGIN_PX, MARGIN_PX],
                             [cam.width - 1 - MARGIN_PX, cam.height - 1 - MARGIN_PX])
            p = cam.backproject([uv], TAG_HEIGHT)[0, :2]
            if all(math.hypot(*(p - q)) > 0.09 for q in xy):
                xy.append(p)
        robots = [RobotView(i, float(p[0]), float(p[1]), rng.uniform(-math.pi, math.pi),
                            TAG_HEIGHT) for i, p in zip(IDS, xy)]
        out.append((render(cam, robots, blur_sigma=BLUR, noise_sigma=NOISE, seed=1000 + k),
                    robots))
    return cam, out


def _crop_detect(det, cam, img, robots):
    """Detections of det in CROP_PX crops around each robot's true image position."""
    dets = []
    for r in robots:
        u, v = cam.project([[r.x, r.y, TAG_HEIGHT]])[0]
        box = (int(u) - CROP_PX, int(v) - CROP_PX, int(u) + CROP_PX, int(v) + CROP_PX)
        dets.extend(d for d in det.detect(img, box) if d.tag_id == r.tag_id)
    return dets


def accuracy(frames=40, log=print, use_apriltag_lib=True):
    """{method: dict(pos (mm array), head (deg array), missed, poses, cpu_ms)} over the same
    frames; method names 'ours <corners>' and 'baseline <corners>'."""
    cam, data = accuracy_frames(frames)
    roster = [RobotTag('r%d' % i, i) for i in IDS]
    loc = Localizer(cam, roster, TAG_SIZE, TAG_HEIGHT)
    sources = {r: TagDetector(r) for r in ('lines', 'none', 'subpix', 'contour')}
    if use_apriltag_lib and apriltag_lib.available():
        sources['apriltag-lib'] = apriltag_lib.AprilTagLibDetector(nthreads=1,
                                                                   quad_decimate=2.0)
    else:
        log('no AprilTag library rows: %s' % ('pupil-apriltags does not import' if
                                              use_apriltag_lib else 'left out'))
    sources['cv-apriltag-crop'] = TagDetector('apriltag')
    crop_frames = max(3, frames // 8)
    baselines = ('lines', 'subpix', 'apriltag-lib')
    res = {}

    def add(name, robots, poses):
        e = res.setdefault(name, dict(pos=[], head=[], missed=0))
        for r in robots:
            p = poses.get(r.tag_id)
            if p is None:
                e['missed'] += 1
                continue
            e['pos'].append(1e3 * math.hypot(p[0] - r.x, p[1] - r.y))
            e['head'].append(abs(math.degrees(wrap_angle(p[2] - r.theta))))

    cpu = {}
    for k, (img, robots) in enumerate(data):
        for name, det in sources.items():
            crops = name.endswith('-crop')
            if crops and k >= crop_frames:
                continue
            c0 = time.process_time()
            dets = _crop_detect(det, cam, img, robots) if crops else det.detect(img)
            cpu.setdefault(name, []).append(time.process_time() - c0)
            poses, _ = loc.locate(dets)
            add('ours ' + name, robots,
                {int(n[1:]): (p.x, p.y, p.theta) for n, p in poses.items()})
            if name in baselines:
                bp = {}
                for d in dets:
                    b = baseline_pose(cam, d.corners, TAG_SIZE)
                    if b is not None:
                        bp[d.tag_id] = (b.x, b.y, b.theta)
                add('baseline ' + name, robots, bp)
    for name, e in res.items():
        e['pos'], e['head'] = np.array(e['pos']), np.array(e['head'])
        e['poses'] = len(e['pos'])
        e['cpu_ms'] = 1e3 * float(np.median(cpu[name.split(' ', 1)[1]]))
    return res


def stats(e):
    pos, head = e['pos'], e['head']
    if not len(pos):
        return None
    return dict(pos_median=float(np.median(pos)), pos_p99=float(np.percentile(pos, 99)),
                head_rms=float(np.sqrt(np.mean(head ** 2))),
                head_p95=float(np.percentile(head, 95)), head_max=float(head.max()),
                over5=100.0 * float(np.mean(head > 5.0)))


def accuracy_rows(res, row, frames):
    """The accuracy rows, three per method, goals in the goal column; only ours with 'lines'
    corners (the default) is judged against them, the others are comparisons."""
    for name, e in res.items():
        s = stats(e)
        judged = name == 'ours lines'
        what = 'loc %s' % name
        cond = '%d poses, %d missed, %s%s' % (
            e['poses'], e['missed'],
            '%d frames' % frames if not name.endswith('-crop') else
            '%d px crops, first frames' % (2 * CROP_PX),
            '' if judged else '; comparison, goal not claimed')
        if s is None:
            row(what + ': position', 'none', '', cond)
            continue
        row(what + ': pos median/p99', '%.3f / %.3f' % (s['pos_median'], s['pos_p99']),
            'mm', cond, '<= 1 / <= 5',
            (s['pos_median'] <= GOALS['pos_median'] and s['pos_p99'] <= GOALS['pos_p99']
             and e['missed'] == 0) if judged else None)
        row(what + ': heading p95/max', '%.3f / %.3f' % (s['head_p95'], s['head_max']),
            'deg', cond, '<= 0.5 / <= 1.5',
            (s['head_p95'] <= GOALS['head_p95'] and s['head_max'] <= GOALS['head_max'])
            if judged else None)
        row(what + ': heading rms/>5deg', '%.3f / %.1f%%' % (s['head_rms'],
                                                                    s['over5']),
            'deg', cond + '; detect %.0f ms cpu/frame' % e['cpu_ms'])


def speed_rows(row, frames):
    for (w, h, f) in ((1280, 720, 933.0), (1920, 1080, 1400.0)):
        for refinement in ('subpix', 'lines'):
            c, wall, found = bench(w, h, f, refinement, frames)
            row('loc detect+pose %dx%d, 4 tags, %s' % (w, h, refinement),
                '%.1f / %.1f' % (c, wall), 'ms',
                'cpu / wall median, 1 thread, full frames only (no search windows), '
                '%.2f found/frame' % found)


def bench_localization(row, quick=False, apriltag_lib_rows=True):
    """The localization rows of benchmarks/run.py's table, through row(what, value, unit,
    conditions, goal='', met=None)."""
    cv2.setNumThreads(1)
    frames = 12 if quick else 40
    res = accuracy(frames, log=lambda m: row('loc note', '-', '', m),
                   use_apriltag_lib=apriltag_lib_rows)
    accuracy_rows(res, row, frames)
    speed_rows(row, 5 if quick else 20)
    from localization_tracking import tracked_rows   # (this folder is on sys.path as a script)
    tracked_rows(row, 60 if quick else 300)


def _print_row(what, value, unit, conditions, goal='', met=None):
    print('  %-44s %14s %-5s %-16s %-4s %s' % (what, value, unit, goal,
                                               {True: 'yes', False: 'NO', None: '-'}[met],
                                               conditions), flush=True)

def main():
    import argparse
    import json
    ap = argparse.ArgumentParser(description='overhead localization benchmarks')
    ap.add_argument('--frames', type=int, default=None)
    ap.add_argument('--speed-only', action='store_true')
    ap.add_argument('--accuracy-only', action='store_true')
    ap.add_argument('--rows-json', help='benchmarks/run.py: write its rows to this JSON file')
    ap.add_argument('--quick', action='store_true', help='with --rows-json: fewer frames')
    ap.add_argument('--no-apriltag-lib', action='store_true',
                    help='leave the AprilTag library (pupil-apriltags) out')
    args = ap.parse_args()
    cv2.setNumThreads(1)
    if args.rows_json:
        rows = []

        def collect(what, value, unit, conditions, goal='', met=None):
            rows.append(dict(what=what, value=value, unit=unit, conditions=conditions,
                             goal=goal, met=met))
            _print_row(what, value, unit, conditions, goal, met)
        bench_localization(collect, args.quick, not args.no_apriltag_lib)
        with open(args.rows_json, 'w') as f:
            json.dump(rows, f)
        return
    print('opencv %s, 1 thread%s' % (cv2.__version__, ', pupil-apriltags' if
                                     apriltag_lib.available() else ''))
    if not args.speed_only:
        frames = args.frames or 40
        accuracy_rows(accuracy(frames, use_apriltag_lib=not args.no_apriltag_lib),
                      _print_row, frames)
    if not args.accuracy_only:
        speed_rows(_print_row, args.frames or 20)


if __name__ == '__main__':
    main()
