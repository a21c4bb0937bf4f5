"""The tracker (overhead_localization/tracker.py) and the roster mapping (roster.py) on rendered
frames: search windows, banded full-frame scans, the duplicate-id rule, unknown ids, occlusion
-> stale -> recovery, a robot leaving the view, and no heading jump on still robots over 1,000
frames (issue 12, "Tests"; reference overhead_localization.md sections 7-8)."""
import math

import numpy as np
import pytest

cv2 = pytest.importorskip('cv2', reason='needs opencv-python-headless (pin in '
                          'catkin_ws/src/overhead_localization/NOTES.md)')

from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.filter import FilterParams  # noqa: E402
from overhead_localization.pose import RobotTag, wrap_angle  # noqa: E402
from overhead_localization.render import (RobotView, add_noise, blur, render,  # noqa: E402
                                          render_clean)
from overhead_localization.roster import robot_tags, tag_geometry  # noqa: E402
from overhead_localization.tracker import Tracker, TrackerParams, merge_boxes  # noqa: E402

TAG_SIZE, TAG_HEIGHT = 0.04, 0.05         # [m]
BLUR, NOISE = 0.5, 2.5                    # [px], [grey levels]
DT = 1.0 / 30.0                           # [s]
CAM720 = PinholeCamera.overhead(Intrinsics.centred(1280, 720, 933.0), 2.0)
CAM1080 = PinholeCamera.overhead(Intrinsics.centred(1920, 1080, 1400.0), 2.0)
ROSTER = {'robots': [{'name': 'robot0', 'tag_id': 0, 'address': '192.168.1.10'},
                     {'name': 'robot7', 'tag_id': 7, 'address': '192.168.1.11',
                      'heading_offset_deg': 0},
                     {'name': 'robot100', 'tag_id': 100, 'address': '192.168.1.12'}],
          'tag_size': TAG_SIZE, 'tag_height': TAG_HEIGHT}


def view(tag_id, x, y, theta):
    return RobotView(tag_id, x, y, theta, TAG_HEIGHT)


def frame(cam, robots, k):
    return render(cam, robots, blur_sigma=BLUR, noise_sigma=NOISE, seed=k)


def tracker(cam=CAM720, **params):
    return Tracker.from_roster(cam, ROSTER, params=TrackerParams(**params))


# --- roster ---------------------------------------------------------------------------------

def test_robot_tags_from_the_roster():
    roster = dict(ROSTER, robots=ROSTER['robots'] + [
        {'name': 'robot5', 'tag_id': 5, 'address': 'x', 'heading_offset_deg': -90}])
    tags = robot_tags(roster)
    assert [t.name for t in tags] == ['robot0', 'robot7', 'robot100', 'robot5']
    assert [t.tag_id for t in tags] == [0, 7, 100, 5]
    assert tags[3].heading_offset == pytest.approx(-math.pi / 2)
    assert tag_geometry(roster) == (TAG_SIZE, TAG_HEIGHT)


@pytest.mark.parametrize('robots, message', [
    ([{'name': 'a'}], r'robots\[0\] \(a\): tag_id missing: give the id'),
    ([{'name': 'a', 'tag_id': 3}, {'name': 'b', 'tag_id': 3}],
     r"robots\[1\] \(b\): tag_id 3 is also a's: give each robot its own tag"),
    ([{'name': 'a', 'tag_id': 587}], r'tag_id 587 is not a tag36h11 id'),
    ([{'name': 'a', 'tag_id': True}], r'tag_id True is not a tag36h11 id'),
    ([{'tag_id': 1}], r'name missing'),
    ([{'name': 'a', 'tag_id': 1}, {'name': 'a', 'tag_id': 2}], r"name 'a' is listed twice"),
    ([{'name': 'a', 'tag_id': 1, 'heading_offset_deg': 'x'}], r'heading_offset_deg'),
    ([], r'non-empty list'),
])
def test_robot_tags_errors_name_the_robot_and_the_fix(robots, message):
    with pytest.raises(ValueError, match=message):
        robot_tags(dict(ROSTER, robots=robots))


def test_tag_geometry_errors():
    with pytest.raises(ValueError, match='tag_size'):
        tag_geometry(dict(ROSTER, tag_size=0))
    with pytest.raises(ValueError, match='tag_height'):
        tag_geometry({'tag_size': 0.04})


def test_merge_boxes():
    assert merge_boxes([(0, 0, 10, 10), (5, 5, 20, 20), (30, 0, 40, 10)]) == \
        [(0, 0, 20, 20), (30, 0, 40, 10)]
    assert merge_boxes([(0, 0, 10, 10), (10, 0, 20, 10)]) == [(0, 0, 10, 10), (10, 0, 20, 10)]


# --- tracking -------------------------------------------------------------------------------

def test_moving_robots_are_tracked_in_windows_between_full_scans():
    """Three robots at top speed (0.13 m/s, turning at up to 4 rad/s) for 90 frames: after the
    first scan cycle (scan_bands frames) each is tracked and measured in every frame, windows
    only except one cycle every full_scan_every frames; poses within 1 mm and 1.5 deg (the
    issue's heading max; 720p). ArucoDetector misses about 2 % of the 19 px tags at 720p with
    every threshold window tried: such a tag is found from its predicted corners.)"""
    tr = tracker()
    bands = tr.params.scan_bands
    scans, worst_pos, worst_head, measured = 0, 0.0, 0.0, 0
    for k in range(90):
        t = k * DT
        robots = [view(0, -0.5 + 0.13 * t, 0.2, 0.0),
                  view(7, 0.3, -0.3 + 0.13 * t, math.pi / 2 + 4.0 * t),
                  view(100, 0.4 * math.cos(0.3 * t), 0.1 + 0.4 * math.sin(0.3 * t),
                       0.3 * t + math.pi / 2)]
        res = tr.process(t, frame(CAM720, robots, k))
        scans += res.full_scan
        assert res.warnings == [] and res.rejected == []
        if k < bands:
            continue
        assert sorted(res.poses) == ['robot0', 'robot100', 'robot7'], k
        measured += len(res.detected)
        for r in robots:
            p = res.poses['robot%d' % r.tag_id]
            worst_pos = max(worst_pos, math.hypot(p.x - r.x, p.y - r.y))
            worst_head = max(worst_head, abs(wrap_angle(p.theta - r.theta)))
        assert res.full_scan == (k % tr.params.full_scan_every < bands), k
        if not res.full_scan:
            assert len(res.windows) == 3
    assert scans == 3 * bands
    print('moving robots, 720p: worst position %.3f mm, heading %.3f deg; %d of %d measured'
          % (1e3 * worst_pos, math.degrees(worst_head), measured, 3 * (90 - bands)))
    assert measured == 3 * (90 - bands)
    assert worst_pos < 1e-3 and math.degrees(worst_head) < 1.5


def still_frames(cam, robots, n, seed, half=64):
    """n frames of still robots with fresh noise around each tag only (the rest of the frame
    is the clean render): detection cost and noise generation scale with the pixels, and only
    the tags' neighbourhoods decide their poses."""
    clean = blur(render_clean(cam, robots), BLUR)
    base = np.clip(np.rint(clean), 0, 255).astype(np.uint8)
    boxes = []
    for r in robots:
        u, v = np.round(cam.project([[r.x, r.y, r.height]])[0]).astype(int)
        boxes.append((max(v - half, 0), v + half, max(u - half, 0), u + half))
    rng = np.random.default_rng(seed)
    for _ in range(n):
        img = base.copy()
        for v0, v1, u0, u1 in boxes:
            img[v0:v1, u0:u1] = add_noise(clean[v0:v1, u0:u1], NOISE, rng)
        yield img


def test_no_heading_jump_on_still_robots_over_1000_frames():
    """Issue 12: still robots over 1,000 frames (1080p, the issue's render, fresh noise each
    frame), one at the centre, one near an image corner, one at theta = 180 deg (the wrap):
    every one is tracked in every frame after the first scan cycle, and its filtered heading
    changes by at most 0.5 deg from one frame to the next; no measurement is rejected."""
    corner = CAM1080.backproject([[60.0, 60.0]], TAG_HEIGHT)[0]
    robots = [view(0, 0.0, 0.0, math.radians(33.0)), view(7, corner[0], corner[1], -2.0),
              view(100, 0.35, -0.25, math.pi)]
    tr = tracker(CAM1080)
    last, steps = {}, {r.tag_id: [] for r in robots}
    for k, img in enumerate(still_frames(CAM1080, robots, 1000, seed=21)):
        res = tr.process(k * DT, img)
        assert res.warnings == [] and res.rejected == [], k    # no outlier, no bad quad
        if k < tr.params.scan_bands:
            continue
        for r in robots:
            p = res.poses['robot%d' % r.tag_id]
            if r.tag_id in last:
                steps[r.tag_id].append(abs(wrap_angle(p.theta - last[r.tag_id])))
            last[r.tag_id] = p.theta
    for tag_id, s in steps.items():
        print('still robot %d: largest heading step %.3f deg over %d frames'
              % (tag_id, math.degrees(max(s)), len(s) + 1))
        assert len(s) == 1000 - tr.params.scan_bands - 1
        assert math.degrees(max(s)) <= 0.5


def test_occlusion_goes_stale_then_recovers():
    """robot7's tag is hidden for longer than stale_after: while hidden it keeps a predicted
    pose (detected False) until stale_after, then has none; the others stay tracked. Shown
    again, it is found by the next scan cycle, which runs back to back while a robot is not
    tracked (so within scan_bands frames, not full_scan_every)."""
    tr = tracker(full_scan_every=1000)
    stale_after = tr.filter_params.stale_after
    everyone = [view(0, -0.3, 0.1, 0.2), view(7, 0.2, -0.1, 1.0), view(100, 0.4, 0.25, -2.5)]
    hidden_from, shown_again = 10, 10 + int(round(2 * stale_after / DT))
    first_back = None
    for k in range(shown_again + 15):
        t = k * DT
        robots = everyone if not hidden_from <= k < shown_again else \
            [r for r in everyone if r.tag_id != 7]
        res = tr.process(t, frame(CAM720, robots, k))
        assert {'robot0', 'robot100'} <= set(res.poses) or k < tr.params.scan_bands
        if hidden_from <= k < shown_again:
            unseen = t - (hidden_from - 1) * DT
            if unseen <= stale_after - 1e-9:
                assert 'robot7' in res.poses and not res.poses['robot7'].detected, k
                assert res.poses['robot7'].age == pytest.approx(unseen)
            elif unseen > stale_after + 1e-9:
                assert 'robot7' not in res.poses, k
        elif k >= shown_again and 'robot7' in res.detected and first_back is None:
            first_back = k
            p = res.poses['robot7']
            assert math.hypot(p.x - 0.2, p.y + 0.1) < 1e-3 and abs(wrap_angle(p.theta - 1)) < 0.01
    assert first_back is not None and first_back - shown_again < tr.params.scan_bands


def test_robot_leaving_the_view_goes_stale():
    """robot0 drives out of the image at top speed: tracked in windows while its tag is in
    view, no pose from stale_after after its last detection on; robot7 stays tracked."""
    tr = tracker()
    edge = CAM720.backproject([[1279.0, 360.0]], TAG_HEIGHT)[0][0]
    x0 = edge - 0.13 * 1.0                      # reaches the image edge after 1 s
    last_seen = None
    for k in range(60):
        t = k * DT
        robots = [view(0, x0 + 0.13 * t, 0.0, 0.0), view(7, -0.3, 0.1, 0.5)]
        res = tr.process(t, frame(CAM720, robots, k))
        if k < tr.params.scan_bands:
            continue
        assert 'robot7' in res.poses
        if 'robot0' in res.detected:
            last_seen = t
            assert robots[0].x < edge
        elif last_seen is not None and t - last_seen > tr.filter_params.stale_after:
            assert 'robot0' not in res.poses, k
    assert last_seen is not None and 60 * DT - last_seen > tr.filter_params.stale_after + DT
    assert 'robot0' not in res.poses


def test_unknown_ids_are_ignored():
    """Tags 3 (twice) and 250 are in no roster: no pose, no warning (not even for 3's
    duplicate) and no rejection names them; robot0 is tracked."""
    tr = tracker(scan_bands=1)
    for k in range(5):
        robots = [view(0, 0.0, 0.0, 0.0), view(3, 0.3, 0.2, 1.0), view(3, -0.3, -0.2, 2.0),
                  view(250, 0.3, -0.2, 0.0)]
        res = tr.process(k * DT, frame(CAM720, robots, k))
        assert set(res.poses) == {'robot0'} and res.warnings == []
        assert all(tag_id in (0, 7, 100) for tag_id, _ in res.rejected)


def test_two_tags_with_one_id_neither_trusted_and_a_warning_names_it():
    """Two tags with id 7 in one full frame: neither is trusted (robot7 gets no pose) and a
    warning names id 7; robot0 is unaffected."""
    tr = tracker(scan_bands=1)
    for k in range(5):
        robots = [view(0, 0.0, 0.0, 0.0), view(7, 0.3, 0.2, 1.0), view(7, -0.3, -0.2, 2.0)]
        res = tr.process(k * DT, frame(CAM720, robots, k))
        assert 'tag id 7 seen twice in one frame: neither trusted' in res.warnings
        assert 'robot7' not in res.poses and 'robot0' in res.poses
        assert 'robot7' not in res.detected


def test_duplicate_across_two_search_windows_is_caught():
    """robot7 and robot0 tracked in windows only (no full scan due); then robot0's tag turns
    into a second 7 inside robot0's window: the two windows each see one 7, and the frame's
    duplicate rule catches it without a full scan."""
    tr = Tracker(CAM720, [RobotTag('robot0', 0), RobotTag('robot7', 7)], TAG_SIZE, TAG_HEIGHT,
                 params=TrackerParams(full_scan_every=1000))   # all of the roster in view
    warned = False
    for k in range(20):
        tag = 0 if k < 10 else 7
        robots = [view(tag, -0.2, 0.0, 0.0), view(7, 0.3, 0.2, 1.0)]
        res = tr.process(k * DT, frame(CAM720, robots, k))
        if k >= 10:
            assert 'robot7' not in res.poses, k
            assert 'robot0' not in res.detected, k     # a 7 never passes for a 0
        if k == 10:
            assert not res.full_scan and len(res.windows) == 2
            assert 'tag id 7 seen twice in one frame: neither trusted' in res.warnings
            warned = True
    assert warned


def test_duplicate_in_another_band_is_caught_by_the_scan_cycle():
    """robot7 tracked; a second tag 7 appears far away, outside every window and in another
    scan band: the next scan cycle finds the id at two places no robot can connect, warns
    naming id 7 and distrusts it; once the copy is gone, a clean cycle trusts robot7 again."""
    tr = tracker(full_scan_every=8)
    real = view(7, 0.3, 0.25, 1.0)                 # top band
    copy = view(7, -0.3, -0.25, 2.0)               # bottom band
    first_warning = back = None
    for k in range(60):
        robots = [view(0, 0.0, 0.0, 0.0), real] + ([copy] if 10 <= k < 30 else [])
        res = tr.process(k * DT, frame(CAM720, robots, k))
        if any('tag id 7' in w for w in res.warnings) and first_warning is None:
            first_warning = k
        if first_warning is not None and k < 30:
            assert 'robot7' not in res.poses, k
        if k >= 30 and 'robot7' in res.poses and back is None:
            back = k
        assert 'robot0' in res.poses or k < tr.params.scan_bands
    assert first_warning is not None and first_warning < 10 + 8 + 2 * tr.params.scan_bands
    assert back is not None and back < 30 + 2 * tr.params.scan_bands + 1


def test_a_tag_missed_in_its_window_is_found_from_its_predicted_corners():
    """ArucoDetector made to miss robot7 in its window (as it does for ~2 % of 720p tags):
    robot7 is still measured, from its predicted corners, and listed as recovered; its pose
    is as accurate as a detection's. Its tag turned round by 90 degrees (another corner order)
    or replaced by tag 100 is not recovered."""
    tr = tracker(full_scan_every=1000)
    real = tr.detector.candidates

    def blind(gray, box=None, min_side=None):
        return [c for c in real(gray, box, min_side) if c.tag_id != 7 or box in tr._bands]
    tr.detector.candidates = blind
    robots = [view(0, -0.3, 0.1, 0.2), view(7, 0.2, -0.1, 1.0), view(100, 0.4, 0.25, -2.5)]
    for k in range(12):
        t = k * DT
        res = tr.process(t, frame(CAM720, robots, k))
        if k >= tr.params.scan_bands:
            assert not res.full_scan and 'robot7' in res.detected and res.recovered == ['robot7']
            p = res.poses['robot7']
            assert math.hypot(p.x - 0.2, p.y + 0.1) < 1e-3 and abs(wrap_angle(p.theta - 1)) < 0.01
    turned = [robots[0], view(7, 0.2, -0.1, 1.0 + math.pi / 2), robots[2]]
    res = tr.process(12 * DT, frame(CAM720, turned, 12))
    assert 'robot7' not in res.detected
    replaced = [robots[0], view(100, 0.2, -0.1, 1.0)]
    res = tr.process(13 * DT, frame(CAM720, replaced, 13))
    assert 'robot7' not in res.detected


def test_tags_on_band_borders_are_found_in_the_first_scan_cycle():
    """Tags centred on each border between two scan bands, at 45 deg (the widest box): every
    one is found within the first cycle, since neighbouring bands overlap by a whole tag."""
    tr = Tracker(CAM720, [RobotTag('r%d' % i, i) for i in range(3)], TAG_SIZE, TAG_HEIGHT)
    step = int(math.ceil(CAM720.height / tr.params.scan_bands))
    borders = [k * step for k in range(1, tr.params.scan_bands)]
    xy = CAM720.backproject([[300.0 + 300 * i, v] for i, v in enumerate(borders)], TAG_HEIGHT)
    robots = [view(i, x, y, math.pi / 4) for i, (x, y, _) in enumerate(xy)]
    seen = set()
    for k in range(tr.params.scan_bands):
        res = tr.process(k * DT, frame(CAM720, robots, k))
        seen |= set(res.detected)
    assert seen == {'r0', 'r1', 'r2'}


def test_bad_tracker_parameters_are_value_errors():
    for bad in (dict(scan_bands=0), dict(full_scan_every=1.5), dict(window_margin=-0.01),
                dict(max_bit_errors=-1)):
        with pytest.raises(ValueError, match='TrackerParams'):
            TrackerParams(**bad)


def test_stamps_going_back_reset_with_a_warning():
    tr = tracker(scan_bands=1)
    robots = [view(0, 0.0, 0.0, 0.0)]
    tr.process(5.0, frame(CAM720, robots, 0))
    res = tr.process(1.0, frame(CAM720, robots, 1))
    assert any('went back' in w for w in res.warnings) and 'robot0' in res.poses


def test_bad_image_is_a_value_error_naming_the_fix():
    tr = tracker()
    with pytest.raises(ValueError, match='mono8'):
        tr.process(0.0, np.zeros((720, 1280, 3), np.uint8))
    with pytest.raises(ValueError, match='intrinsics of this image size'):
        tr.process(0.0, np.zeros((1080, 1920), np.uint8))


def test_heading_offset_from_the_roster_is_applied():
    roster = dict(ROSTER, robots=[{'name': 'r', 'tag_id': 7, 'heading_offset_deg': 90}])
    tr = Tracker.from_roster(CAM720, roster, params=TrackerParams(scan_bands=1))
    res = tr.process(0.0, frame(CAM720, [view(7, 0.1, 0.1, 0.5)], 0))
    assert res.poses['r'].theta == pytest.approx(0.5 + math.pi / 2, abs=0.01)


def test_filter_parameters_reach_the_filters():
    tr = Tracker(CAM720, [RobotTag('r', 7)], TAG_SIZE, TAG_HEIGHT,
                 filter_params=FilterParams(stale_after=0.1), params=TrackerParams(scan_bands=1))
    tr.process(0.0, frame(CAM720, [view(7, 0.1, 0.1, 0.5)], 0))
    assert 'r' in tr.process(0.09, frame(CAM720, [], 1)).poses
    assert 'r' not in tr.process(0.11, frame(CAM720, [], 2)).poses
