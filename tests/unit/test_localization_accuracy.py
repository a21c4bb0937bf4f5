"""The overhead localization's accuracy goals on the issue's render (reference
overhead_localization.md section 7): 1920 x 1080, f = 1400 px, camera 2 m above the floor,
4 cm tags (black square) 5 cm above the floor, blur 0.5 px, noise 2.5 grey levels.

Goals (never loosened here; a miss is reported): position error median <= 1 mm, p99 <= 5 mm;
heading error p95 <= 0.5 deg, max <= 1.5 deg; a still robot's consecutive headings differ by at
most 0.5 deg; the same with a camera tilted by 2 deg whose pose is known."""
import math

import numpy as np
import pytest

import cv2  # noqa: E402 (opencv-python-headless, pinned in requirements.txt)

from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.detect import TagDetector  # noqa: E402
from overhead_localization.pose import Localizer, RobotTag, wrap_angle  # noqa: E402
from overhead_localization.render import (RobotView, add_noise, blur, render,  # noqa: E402
                                          render_clean)

K1080 = Intrinsics.centred(1920, 1080, 1400.0)
TAG_SIZE, TAG_HEIGHT = 0.04, 0.05         # [m]
BLUR, NOISE = 0.5, 2.5                    # [px], [grey levels]
IDS = [0, 7, 100, 586]
ROSTER = [RobotTag('robot%d' % i, tag_id) for i, tag_id in enumerate(IDS)]
MARGIN_PX = 45                            # a robot's disc (7 cm) is 50 px across at 1080p


def field_positions(cam, nu=8, nv=5):
    """Tag positions on the plane z = TAG_HEIGHT seen on a pixel grid over the whole image,
    its corners included (MARGIN_PX in from the edges)."""
    u = np.linspace(MARGIN_PX, cam.width - 1 - MARGIN_PX, nu)
    v = np.linspace(MARGIN_PX, cam.height - 1 - MARGIN_PX, nv)
    uv = np.array([(a, b) for a in u for b in v])
    return cam.backproject(uv, TAG_HEIGHT)[:, :2]


def run_field(cam, est_cam, passes=3, refinement='lines', seed=0):
    """Every field position, 4 tags a frame, random headings: the errors of the poses found
    with est_cam (the camera the localizer believes in)."""
    rng = np.random.default_rng(seed)
    det = TagDetector(refinement)
    loc = Localizer(est_cam, ROSTER, TAG_SIZE, TAG_HEIGHT)
    pos = field_positions(cam)
    pos_err, head_err, missed = [], [], 0
    frame = 0
    for _ in range(passes):
        order = rng.permutation(len(pos))
        for start in range(0, len(order), 4):
            robots = [RobotView(IDS[k], pos[i, 0], pos[i, 1], rng.uniform(-math.pi, math.pi),
                                TAG_HEIGHT) for k, i in enumerate(order[start:start + 4])]
            img = render(cam, robots, blur_sigma=BLUR, noise_sigma=NOISE, seed=frame)
            frame += 1
            poses, _ = loc.locate(det.detect(img))
            for r in robots:
                p = poses.get('robot%d' % IDS.index(r.tag_id))
                if p is None:
                    missed += 1
                    continue
                pos_err.append(math.hypot(p.x - r.x, p.y - r.y))
                head_err.append(abs(math.degrees(wrap_angle(p.theta - r.theta))))
    return np.array(pos_err) * 1e3, np.array(head_err), missed


def summary(name, pos_mm, head_deg, missed):
    text = ('%s: %d poses, %d missed; position median %.3f p99 %.3f max %.3f mm; heading '
            'rms %.3f p95 %.3f max %.3f deg'
            % (name, len(pos_mm), missed, np.median(pos_mm), np.percentile(pos_mm, 99),
               pos_mm.max(), np.sqrt(np.mean(head_deg ** 2)), np.percentile(head_deg, 95),
               head_deg.max()))
    print(text)
    return text


def assert_goals(pos_mm, head_deg, missed, text):
    assert missed == 0, text
    assert np.median(pos_mm) <= 1.0, text
    assert np.percentile(pos_mm, 99) <= 5.0, text
    assert np.percentile(head_deg, 95) <= 0.5, text
    assert head_deg.max() <= 1.5, text


def test_field_of_view_accuracy():
    cam = PinholeCamera.overhead(K1080, 2.0)
    result = run_field(cam, cam)
    assert_goals(*result, summary('level camera, lines', *result))


def test_field_of_view_accuracy_subpix_reported():
    """OpenCV's SUBPIX refinement (the reference's default backend) for comparison: its
    figures are printed; it is expected to miss the heading goals (0.5 px corners)."""
    cam = PinholeCamera.overhead(K1080, 2.0)
    result = run_field(cam, cam, passes=1, refinement='subpix')
    summary('level camera, subpix', *result)
    assert result[2] == 0 and np.median(result[0]) <= 1.0


def test_tilted_camera_with_known_pose():
    cam = PinholeCamera.overhead(K1080, 2.0, tilt_x_deg=2.0 * math.cos(0.6),
                                 tilt_y_deg=2.0 * math.sin(0.6))
    result = run_field(cam, cam, passes=2, seed=1)
    assert_goals(*result, summary('2 deg tilt, known', *result))
    level = PinholeCamera.overhead(K1080, 2.0)
    wrong = run_field(cam, level, passes=1, seed=1)
    summary('2 deg tilt, assumed level', *wrong)
    assert np.median(wrong[0]) > 20.0       # the reference's ~70 mm: calibrate the pose


@pytest.mark.parametrize('where', ['centre', 'corner'])
def test_still_robot_heading_is_steady(where):
    """200 frames of one scene with fresh noise each: consecutive headings within 0.5 deg.
    The first frame is a full-frame scan; the others are ROI crops (96 px around the last
    position, as the node will track), which keeps the test short: noise and detection cost
    scale with the pixels."""
    cam = PinholeCamera.overhead(K1080, 2.0)
    xy = (0.0, 0.0) if where == 'centre' else tuple(field_positions(cam, 2, 2)[0])
    robot = RobotView(7, xy[0], xy[1], math.radians(33.0), TAG_HEIGHT)
    clean = blur(render_clean(cam, [robot]), BLUR)
    det = TagDetector()
    loc = Localizer(cam, [RobotTag('robot1', 7)], TAG_SIZE, TAG_HEIGHT)
    rng = np.random.default_rng(11)
    theta, box = [], None
    for _ in range(200):
        if box is None:
            dets = det.detect(add_noise(clean, NOISE, rng))
        else:
            u0, v0, u1, v1 = box
            frame = np.zeros(clean.shape, np.uint8)
            frame[v0:v1, u0:u1] = add_noise(clean[v0:v1, u0:u1], NOISE, rng)
            dets = det.detect(frame, box)
        poses, _ = loc.locate(dets)
        theta.append(poses['robot1'].theta)
        u, v = np.round(cam.project([[poses['robot1'].x, poses['robot1'].y, TAG_HEIGHT]])[0])
        box = (max(int(u) - 96, 0), max(int(v) - 96, 0), int(u) + 96, int(v) + 96)
    theta = np.array(theta)
    steps = np.degrees(np.abs(wrap_angle(np.diff(theta))))
    err = np.degrees(wrap_angle(theta - robot.theta))
    print('still robot at the %s: heading error mean %.3f std %.3f deg, largest step %.3f deg'
          % (where, err.mean(), err.std(), steps.max()))
    assert steps.max() <= 0.5
