"""Overhead localization speed (ROS-free core): detection + planar poses per frame, 4 tags, one
OpenCV thread, at 1280 x 720 (f = 933 px) and 1920 x 1080 (f = 1400 px), camera 2 m up, 4 cm
tags 5 cm up, blur 0.5 px, noise 2.5. Prints CPU time (time.process_time, this process) and
wall time per frame, medians over the frames; rendering is not timed. A loaded machine inflates
both: compare the rows of one run.

  python benchmarks/localization.py [frames]
"""
import math
import os
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'catkin_ws',
                                'src', 'overhead_localization', 'src'))
from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.detect import TagDetector  # noqa: E402
from overhead_localization.pose import Localizer, RobotTag  # noqa: E402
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


def main():
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    cv2.setNumThreads(1)
    print('opencv %s, %d frames, 4 tags, 1 thread' % (cv2.__version__, frames))
    print('%-10s %-8s %10s %10s %8s' % ('image', 'refine', 'cpu ms', 'wall ms', 'found'))
    for (w, h, f) in ((1280, 720, 933.0), (1920, 1080, 1400.0)):
        for refinement in ('none', 'subpix', 'contour', 'lines'):
            cpu, wall, found = bench(w, h, f, refinement, frames)
            print('%-10s %-8s %10.1f %10.1f %8.2f' % ('%dx%d' % (w, h), refinement, cpu, wall,
                                                      found))


if __name__ == '__main__':
    main()
