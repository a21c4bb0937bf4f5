"""overhead_localization.calibration and camera_info: the camera's pose in world from floor
reference tags (reference overhead_localization.md section 8.3), the camera-pose YAML file,
intrinsics from camera_info, undistortion, and nodes/calibrate's file mode.

The render is the issue's (1920 x 1080, f = 1400 px, camera 2 m up, blur 0.5 px, noise 2.5 grey
levels), with the camera tilted by 2 deg, 3 and 2 cm off the origin and yawed by 0.5 deg. The
reference tags lie flat on the floor near the image's corners (and edges), their positions
rounded to the millimetre as a survey would give them."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import cv2  # noqa: E402 (opencv-python-headless, pinned in requirements.txt)
import yaml  # noqa: E402

from overhead_localization.calibration import (CalibrationError, CameraPose,  # noqa: E402
                                               ReferenceTag, calibrate_from_detections,
                                               calibrate_image, format_camera_pose,
                                               load_camera_pose, load_reference_tags,
                                               overhead_angles_deg, parse_camera_pose,
                                               write_camera_pose)
from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.camera_info import (distort_pixels, gray_from_image,  # noqa: E402
                                               intrinsics_from_camera_info,
                                               load_camera_info_yaml, undistort_pixels)
from overhead_localization.detect import TagDetector  # noqa: E402
from overhead_localization.render import RobotView, Scene, render  # noqa: E402

from test_localization_accuracy import (K1080, assert_goals, run_field,  # noqa: E402
                                        summary)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CALIBRATE = os.path.join(ROOT, 'catkin_ws', 'src', 'overhead_localization', 'nodes', 'calibrate')
BLUR, NOISE = 0.5, 2.5
CORNERS_UV = [(150, 120), (1770, 120), (150, 960), (1770, 960)]
EDGES_UV = [(960, 120), (960, 960), (150, 540), (1770, 540)]


def true_camera():
    return PinholeCamera.overhead(K1080, 2.0, x=0.03, y=-0.02,
                                  tilt_x_deg=2.0 * math.cos(0.6),
                                  tilt_y_deg=2.0 * math.sin(0.6), yaw_deg=0.5)


def reference_tags(cam, uv, size, first_id=20):
    """Tags flat on the floor where cam sees the pixels uv, surveyed to the millimetre, each
    turned differently."""
    xy = cam.backproject(np.array(uv, float), 0.0)[:, :2]
    return [ReferenceTag(first_id + i, round(float(x), 3), round(float(y), 3), size, 0.7 * i)
            for i, (x, y) in enumerate(xy)]


def render_references(cam, refs, seed=0):
    scene = Scene(tag_size=refs[0].size, disc_radius=0.0)
    return render(cam, [RobotView(r.id, r.x, r.y, r.theta, r.z) for r in refs], scene,
                  blur_sigma=BLUR, noise_sigma=NOISE, seed=seed)


def rotation_error_deg(Ra, Rb):
    """The angle of Ra^T Rb [deg], from its rotation vector (acos of the trace cannot resolve
    angles below about 1e-6 deg in float64)."""
    rvec, _ = cv2.Rodrigues(Ra.T @ Rb)
    return math.degrees(float(np.linalg.norm(rvec)))


# ---------------------------------------------------------------------------------------------
# Recovering a known pose

@pytest.mark.parametrize('layout, size, pos_mm, rot_deg', [
    ('4 corners', 0.10, 0.5, 0.010),
    ('4 corners', 0.04, 1.0, 0.020),
    ('8 corners and edges', 0.10, 0.3, 0.005),
])
def test_calibration_recovers_a_tilted_offset_camera(layout, size, pos_mm, rot_deg):
    """Bounds from the measurement (5 seeds each, NOTES.md): 10 cm tags at the 4 corners
    0.14 mm / 0.003 deg; 4 cm tags 0.23 mm / 0.005 deg; 8 tags 0.06 mm / 0.002 deg."""
    cam = true_camera()
    uv = CORNERS_UV + (EDGES_UV if layout.startswith('8') else [])
    refs = reference_tags(cam, uv, size)
    for seed in range(2):
        pose = calibrate_image(render_references(cam, refs, seed), refs, K1080)
        dpos = np.linalg.norm(pose.position - cam.C) * 1e3
        drot = rotation_error_deg(pose.rotation, cam.R)
        print('%s, %g m tags, seed %d: position error %.3f mm, rotation error %.4f deg, '
              'reprojection rms %.3f px, 1-sigma %s mm / %s deg'
              % (layout, size, seed, dpos, drot, pose.reprojection_rms_px,
                 np.round(np.array(pose.position_std_m) * 1e3, 3),
                 np.round(pose.rotation_std_deg, 4)))
        assert dpos <= pos_mm and drot <= rot_deg
        assert pose.tilt_deg == pytest.approx(2.0, abs=rot_deg)
        assert pose.reprojection_rms_px < 0.2
        assert sorted(pose.tags_used) == sorted(r.id for r in refs)
        # the 1-sigma figures are honest: the error is within 5 sigma
        assert dpos <= 5e3 * np.linalg.norm(pose.position_std_m)


@pytest.mark.parametrize('survey_mm', [0.0, 0.5])
def test_robots_meet_the_goals_over_the_field_after_calibration(survey_mm):
    """The issue's goals over the whole field of view (corners included) with the camera pose
    from the calibration, not the true one: position median <= 1 mm, p99 <= 5 mm; heading
    p95 <= 0.5 deg, max <= 1.5 deg. Also with the reference tags surveyed with errors (sigma
    survey_mm in x and y, a quarter of a degree per mm in theta): robot positions are about as
    far off as the survey (NOTES.md: 1 mm gives a 0.7-1 mm median, 2 mm gives 1.5-2)."""
    cam = true_camera()
    refs = reference_tags(cam, CORNERS_UV, 0.10)
    img = render_references(cam, refs, seed=5)
    rng = np.random.default_rng(4)
    e = survey_mm * 1e-3
    surveyed = [ReferenceTag(r.id, r.x + rng.normal(0, e), r.y + rng.normal(0, e), r.size,
                             r.theta + rng.normal(0, math.radians(0.25 * survey_mm)))
                for r in refs]
    pose = calibrate_image(img, surveyed, K1080)
    print('survey sigma %g mm: camera %.2f mm and %.4f deg off, reprojection rms %.3f px'
          % (survey_mm, np.linalg.norm(pose.position - cam.C) * 1e3,
             rotation_error_deg(pose.rotation, cam.R), pose.reprojection_rms_px))
    est = pose.camera(K1080)
    result = run_field(cam, est, passes=3 if survey_mm == 0 else 1, seed=3)
    assert_goals(*result, summary('2 deg tilt, calibrated from 4 tags, survey sigma %g mm'
                                  % survey_mm, *result))


def test_calibration_with_lens_distortion():
    """A barrel-distorted image (plumb_bob k1 = -0.12, k2 = 0.05, small tangential terms) with
    its D: the pose comes out as without distortion; ignoring D does not."""
    cam = true_camera()
    refs = reference_tags(cam, CORNERS_UV + EDGES_UV, 0.10)
    ideal = render_references(cam, refs, seed=2)
    K, D = K1080.K, np.array([-0.12, 0.05, 3e-4, -2e-4, 0.0])
    # the raw image: raw pixel p shows the ideal image at undistort(p)
    v, u = np.mgrid[0:K1080.height, 0:K1080.width].astype(np.float64)
    src = undistort_pixels(np.column_stack([u.ravel(), v.ravel()]), K, D)
    mx = src[:, 0].reshape(u.shape).astype(np.float32)
    my = src[:, 1].reshape(u.shape).astype(np.float32)
    raw = cv2.remap(ideal, mx, my, cv2.INTER_LINEAR, borderValue=128)
    pose = calibrate_image(raw, refs, K1080, D)
    dpos = np.linalg.norm(pose.position - cam.C) * 1e3
    drot = rotation_error_deg(pose.rotation, cam.R)
    print('distorted: position error %.3f mm, rotation error %.4f deg, rms %.3f px'
          % (dpos, drot, pose.reprojection_rms_px))
    assert dpos <= 0.5 and drot <= 0.01
    with pytest.raises(CalibrationError, match='reprojection RMS'):
        calibrate_image(raw, refs, K1080, None)


# ---------------------------------------------------------------------------------------------
# Bad input: clear errors

@pytest.fixture(scope='module')
def frame():
    cam = true_camera()
    refs = reference_tags(cam, CORNERS_UV + EDGES_UV, 0.10)
    img = render_references(cam, refs, seed=7)
    return cam, refs, img, TagDetector().detect(img)


def test_three_tags_only_names_the_missing_ids(frame):
    cam, refs, img, dets = frame
    seen = [d for d in dets if d.tag_id in (20, 21, 22)]
    with pytest.raises(CalibrationError) as e:
        calibrate_from_detections(seen, refs, K1080)
    msg = str(e.value)
    print(msg)
    assert 'only 3 of the 8 reference tags seen' in msg
    assert 'Missing: 23, 24, 25, 26, 27' in msg


def test_unseen_tag_is_named_but_four_suffice(frame):
    cam, refs, img, dets = frame
    pose = calibrate_from_detections([d for d in dets if d.tag_id != 24], refs, K1080)
    assert pose.tags_missing == (24,)
    assert 'reference_tags_not_seen: [24]' in format_camera_pose(pose)


def test_tags_on_a_line_are_degenerate(frame):
    cam, refs, img, dets = frame
    line = reference_tags(cam, [(150, 540), (600, 540), (1100, 540), (1770, 540)], 0.10, 40)
    limg = render_references(cam, line, seed=1)
    with pytest.raises(CalibrationError, match='lie .almost. on one line'):
        calibrate_image(limg, line, K1080)


def test_a_wrong_theta_is_diagnosed(frame):
    cam, refs, img, dets = frame
    bad = list(refs)
    bad[2] = ReferenceTag(bad[2].id, bad[2].x, bad[2].y, bad[2].size,
                          bad[2].theta + math.pi / 2)
    with pytest.raises(CalibrationError) as e:
        calibrate_from_detections(dets, bad, K1080)
    print(e.value)
    assert 'tag 22 is' in str(e.value)
    assert 'fits with its theta turned by -90 deg' in str(e.value)


def test_a_misplaced_tag_is_named(frame):
    cam, refs, img, dets = frame
    bad = list(refs)
    bad[5] = ReferenceTag(bad[5].id, bad[5].x + 0.03, bad[5].y, bad[5].size, bad[5].theta)
    with pytest.raises(CalibrationError) as e:
        calibrate_from_detections(dets, bad, K1080)
    print(e.value)
    assert str(e.value).split(': ', 1)[1].startswith('tag 25 is')


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize('text, match', [
    ('- {id: 1, x: 0, y: 0, size: 0.1}\n- {x: 1, y: 0, size: 0.1}\n',
     r'entry 1: id None must be a tag36h11 id'),
    ('- {id: 1, x: 0, y: 0}\n', r"entry 0 \(id 1\): key 'size' is missing"),
    ('- {id: 1, x: 0, y: 0, size: 0.1}\n- {id: 1, x: 1, y: 0, size: 0.1}\n',
     'id 1 is listed twice'),
    ('- {id: 1, x: 0, y: 0, size: 0.1, heading: 3}\n', r'unknown key\(s\) heading'),
    ('- {id: 1, x: 0, y: zero, size: 0.1}\n', "y = 'zero' is not a finite number"),
    ('- {id: 1, x: 0, y: 0, size: 0.1\n', 'not valid YAML'),
    ('{id: 1, x: 0, y: 0, size: 0.1}\n', 'expected a YAML list'),
    ('- {id: 1, x: 0, y: 0, size: 0.1}\n- {id: 2, x: 0.05, y: 0, size: 0.1}\n',
     'tags 1 and 2 overlap'),
])
def test_malformed_reference_tags_file(tmp_path, text, match):
    path = write(tmp_path, 'refs.yaml', text)
    with pytest.raises(ValueError, match=match) as e:
        load_reference_tags(path)
    assert path in str(e.value)


def test_reference_tags_file_forms(tmp_path):
    path = write(tmp_path, 'refs.yaml', 'reference_tags:\n'
                 '  - {id: 3, x: 1, y: -0.5, size: 0.08, theta_deg: 90, z: 0.002}\n'
                 '  - {id: 4, x: -1, y: 0.5, size: 0.08, theta: 1.0}\n')
    a, b = load_reference_tags(path)
    assert (a.id, a.x, a.y, a.size, a.z) == (3, 1.0, -0.5, 0.08, 0.002)
    assert a.theta == pytest.approx(math.pi / 2) and b.theta == 1.0 and b.z == 0.0


# ---------------------------------------------------------------------------------------------
# The camera-pose file

def test_camera_pose_file_round_trip(tmp_path, frame):
    cam, refs, img, dets = frame
    pose = calibrate_from_detections(dets, refs, K1080)
    path = str(tmp_path / 'camera_pose.yaml')
    text = write_camera_pose(path, pose)
    print(text)
    doc = yaml.safe_load(text)
    assert doc['frame_id'] == 'world' and doc['child_frame_id'] == 'overhead_camera'
    assert doc['units']['position'] == 'm'
    assert doc['reprojection_rms_px'] == pytest.approx(pose.reprojection_rms_px, abs=1e-4)
    back = load_camera_pose(path)
    assert np.allclose(back.position, pose.position, atol=1e-9)
    assert rotation_error_deg(back.rotation, pose.rotation) < 1e-6
    assert back.tags_used == pose.tags_used
    cam2 = load_camera_pose(path, K1080)
    assert isinstance(cam2, PinholeCamera)
    p = [[0.3, -0.2, 0.05]]
    assert np.allclose(cam2.project(p), PinholeCamera(K1080, pose.rotation,
                                                      pose.position).project(p), atol=1e-6)
    with pytest.raises(ValueError, match='calibrated at 1920 x 1080 px'):
        load_camera_pose(path, Intrinsics.centred(1280, 720, 933.0))
    with pytest.raises(ValueError, match='run the calibration again'):
        load_camera_pose(path, Intrinsics.centred(1920, 1080, 1500.0))


def test_camera_pose_by_hand(tmp_path):
    path = write(tmp_path, 'pose.yaml', 'frame_id: world\nposition: {x: 0.1, y: 0, z: 2.2}\n'
                 'overhead_deg: {tilt_x: 1.5, tilt_y: -0.5, yaw: 90}\n')
    cam = load_camera_pose(path, K1080)
    ref = PinholeCamera.overhead(K1080, 2.2, 0.1, 0.0, 1.5, -0.5, 90)
    assert np.allclose(cam.R, ref.R, atol=1e-12) and np.allclose(cam.C, ref.C)
    assert overhead_angles_deg(ref.R) == pytest.approx((1.5, -0.5, 90.0))


@pytest.mark.parametrize('text, match', [
    ('position: {x: 0, y: 0, z: 2}\n', "rotation is missing"),
    ('position: {x: 0, y: 0}\noverhead_deg: {tilt_x: 0, tilt_y: 0, yaw: 0}\n',
     'position must be a mapping'),
    ('frame_id: map\nposition: {x: 0, y: 0, z: 2}\n'
     'overhead_deg: {tilt_x: 0, tilt_y: 0, yaw: 0}\n', "frame_id is 'map'"),
    ('position: {x: 0, y: 0, z: 2}\norientation: {x: 1, y: 0, z: 0, w: 0}\n'
     'overhead_deg: {tilt_x: 1, tilt_y: 0, yaw: 0}\n', 'disagree by 1.0000 deg'),
    ('position: {x: 0, y: 0, z: 2}\norientation: {x: 0, y: 0, z: 0, w: 1}\n',
     'look down'),
    ('position: {x: 0, y: 0, z: 2}\norientation: {x: 1, y: 0, z: 0, w: 0.5}\n', 'norm'),
    ('position: [0, 0, 2\n', 'not valid YAML'),
])
def test_malformed_camera_pose_file(tmp_path, text, match):
    path = write(tmp_path, 'pose.yaml', text)
    with pytest.raises(ValueError, match=match):
        load_camera_pose(path)


def test_written_angles_agree_with_the_quaternion():
    R = PinholeCamera.overhead(K1080, 2.0, tilt_x_deg=-1.2, tilt_y_deg=2.5, yaw_deg=-170).R
    doc = yaml.safe_load(format_camera_pose(CameraPose(R, np.array([0, 0, 2.0]))))
    assert rotation_error_deg(parse_camera_pose(doc).rotation, R) < 1e-6
    del doc['orientation'], doc['rotation_matrix']
    assert rotation_error_deg(parse_camera_pose(doc).rotation, R) < 1e-5


# ---------------------------------------------------------------------------------------------
# camera_info and images

CAMERA_INFO_YAML = """image_width: 1280
image_height: 720
camera_name: overhead_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [930.5, 0, 641.2, 0, 935.25, 355.75, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.1, 0.02, 0.001, -0.0005, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [930.5, 0, 641.2, 0, 0, 935.25, 355.75, 0, 0, 0, 1, 0]
"""


def test_camera_info_yaml(tmp_path):
    intr, D = load_camera_info_yaml(write(tmp_path, 'info.yaml', CAMERA_INFO_YAML))
    assert (intr.fx, intr.fy, intr.cx, intr.cy) == (930.5, 935.25, 641.2, 355.75)
    assert (intr.width, intr.height) == (1280, 720)
    assert D.tolist() == [-0.1, 0.02, 0.001, -0.0005, 0.0]
    with pytest.raises(ValueError, match="key 'camera_matrix' missing"):
        load_camera_info_yaml(write(tmp_path, 'bad.yaml', 'image_width: 1\nimage_height: 1\n'))


def test_intrinsics_from_camera_info_checks():
    K = [930.5, 0, 641.2, 0, 935.25, 355.75, 0, 0, 1]
    intr, D = intrinsics_from_camera_info(K, [], 1280, 720)
    assert D.tolist() == [0.0] * 5 and intr.cx == 641.2 and intr.cy == 355.75
    with pytest.raises(ValueError, match='column-major'):
        intrinsics_from_camera_info(np.reshape(K, (3, 3)).T.ravel(), [], 1280, 720)
    with pytest.raises(ValueError, match='not calibrated'):
        intrinsics_from_camera_info([0] * 9, [], 1280, 720)
    with pytest.raises(ValueError, match="'equidistant' is not supported"):
        intrinsics_from_camera_info(K, [0.1, 0, 0, 0], 1280, 720, 'equidistant')
    with pytest.raises(ValueError, match='D has 4 coefficients'):
        intrinsics_from_camera_info(K, [0.1, 0, 0, 0], 1280, 720)


def test_undistortion_inverts_distortion_with_pixel_centres_at_integers():
    K = np.array([[930.5, 0, 641.2], [0, 935.25, 355.75], [0, 0, 1.0]])
    D = np.array([-0.25, 0.08, 0.001, -0.0005, -0.01])
    rng = np.random.default_rng(0)
    ideal = np.column_stack([rng.uniform(-0.5, 1279.5, 200), rng.uniform(-0.5, 719.5, 200)])
    raw = distort_pixels(ideal, K, D)
    assert np.max(np.abs(undistort_pixels(raw, K, D) - ideal)) < 1e-6
    # the principal point is a fixed point: no half-pixel shift anywhere
    assert np.allclose(undistort_pixels([[641.2, 355.75]], K, D), [[641.2, 355.75]],
                       atol=1e-9)
    assert np.array_equal(undistort_pixels(ideal, K, np.zeros(5)), ideal)


def test_gray_from_image_encodings():
    rng = np.random.default_rng(0)
    bgr = rng.integers(0, 256, (5, 7, 3), dtype=np.uint8)
    step = 7 * 3 + 3                                   # padded rows
    data = np.zeros((5, step), np.uint8)
    data[:, :21] = bgr.reshape(5, 21)
    gray = gray_from_image('bgr8', 7, 5, step, data.tobytes())
    assert np.max(np.abs(gray.astype(int) - cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY))) <= 1
    rgb = gray_from_image('rgb8', 7, 5, step,
                          np.pad(bgr[..., ::-1].reshape(5, 21), ((0, 0), (0, 3))).tobytes())
    assert np.array_equal(rgb, gray)
    mono = rng.integers(0, 256, (5, 8), dtype=np.uint8)
    assert np.array_equal(gray_from_image('mono8', 7, 5, 8, mono.tobytes()), mono[:, :7])
    with pytest.raises(ValueError, match="'mono16' is not supported"):
        gray_from_image('mono16', 7, 5, 14, bytes(70))


# ---------------------------------------------------------------------------------------------
# nodes/calibrate

def run_calibrate(*args):
    return subprocess.run([sys.executable, CALIBRATE] + list(args), capture_output=True,
                          text=True, timeout=120)


def test_calibrate_command_file_mode(tmp_path, frame):
    cam, refs, img, dets = frame
    image = str(tmp_path / 'frame.png')
    cv2.imwrite(image, img)
    info = write(tmp_path, 'info.yaml', CAMERA_INFO_YAML.replace('1280', '1920').replace(
        '720', '1080').replace('930.5, 0, 641.2, 0, 935.25, 355.75',
                               '1400, 0, 959.5, 0, 1400, 539.5').replace(
        '-0.1, 0.02, 0.001, -0.0005, 0', '0, 0, 0, 0, 0'))
    refs_path = write(tmp_path, 'refs.yaml', ''.join(
        '- {id: %d, x: %r, y: %r, size: %r, theta: %r}\n' % (r.id, r.x, r.y, r.size, r.theta)
        for r in refs))
    out = str(tmp_path / 'camera_pose.yaml')
    res = run_calibrate('--image', image, '--camera-info', info, '--references', refs_path,
                        '--out', out)
    print(res.stdout, res.stderr)
    assert res.returncode == 0, res.stderr
    assert 'reprojection RMS' in res.stdout
    pose = load_camera_pose(out)
    assert np.linalg.norm(pose.position - cam.C) < 1e-3
    assert rotation_error_deg(pose.rotation, cam.R) < 0.02
    # refused: 3 tags only -> exit 1, the reason on stderr, no file written
    three = write(tmp_path, 'three.yaml', ''.join(
        '- {id: %d, x: %r, y: %r, size: %r}\n' % (r.id, r.x, r.y, r.size) for r in refs[:3]))
    out2 = str(tmp_path / 'none.yaml')
    res = run_calibrate('--image', image, '--camera-info', info, '--references', three,
                        '--out', out2)
    assert res.returncode == 1 and 'lists only 3 tag(s) (20, 21, 22)' in res.stderr
    assert not os.path.exists(out2)
    res = run_calibrate('--references', three, '--out', out2)
    assert res.returncode == 2 and 'either --image and --camera-info' in res.stderr
