"""overhead_localization.tags against the official tag36h11 images (AprilRobotics apriltag-imgs,
shared/data/apriltag-imgs/tag36h11): OpenCV's drawing turned to the official orientation must be
the official PNG pixel for pixel, white border included."""
import os

import numpy as np
import pytest

import cv2  # noqa: E402 (opencv-python-headless, pinned in requirements.txt)

from overhead_localization.tags import TAG36H11_IDS, official_png_name, tag_bitmap  # noqa: E402

# Five official images travel with the tests (tests/data/tag36h11, with their BSD licence);
# the whole set (every id) is read from shared/data beside the clone when it is there.
VENDORED = os.path.join(os.path.dirname(__file__), '..', 'data', 'tag36h11')
OFFICIAL = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'shared', 'data',
                        'apriltag-imgs', 'tag36h11')
if not os.path.isdir(OFFICIAL):      # a worktree sits beside the main clone
    OFFICIAL = '/work/shared/data/apriltag-imgs/tag36h11'
needs_official = pytest.mark.skipif(
    not os.path.isdir(OFFICIAL),
    reason='the official images (shared/data/apriltag-imgs/tag36h11) are not beside this '
           'clone: a user clone has no ../shared (tests/data/tag36h11 has five of them)')


def official(tag_id, folder=None):
    folder = folder or (OFFICIAL if os.path.isdir(OFFICIAL) else VENDORED)
    png = cv2.imread(os.path.join(folder, official_png_name(tag_id)), cv2.IMREAD_UNCHANGED)
    assert png is not None and png.shape == (10, 10, 4)
    assert np.all(png[..., 3] == 255), 'tag36h11 PNGs are opaque'
    assert np.all(png[..., 0] == png[..., 1]) and np.all(png[..., 1] == png[..., 2])
    return png[..., 0]


@pytest.mark.parametrize('tag_id', [0, 1, 7, 100, 586])
def test_bitmap_is_the_official_image(tag_id):
    assert np.array_equal(tag_bitmap(tag_id), official(tag_id, VENDORED))


@needs_official
def test_every_id_matches_and_opencv_draws_it_turned_by_180_degrees():
    """Every id 0..586: tag_bitmap equals the PNG; OpenCV's raw drawing (black square only) is
    the PNG's black square turned by 180 degrees, neither flipped nor transposed."""
    d = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
    for tag_id in range(TAG36H11_IDS):
        png = official(tag_id)
        assert np.array_equal(tag_bitmap(tag_id), png), tag_id
        raw = cv2.aruco.generateImageMarker(d, tag_id, 8)
        inner = png[1:-1, 1:-1]
        assert np.array_equal(np.rot90(raw, 2), inner), tag_id
        assert not np.array_equal(raw, inner), tag_id


def test_bitmap_layout():
    bm = tag_bitmap(7, cell_px=3)
    assert bm.shape == (30, 30) and bm.dtype == np.uint8
    assert np.all(bm[:3] == 255) and np.all(bm[:, -3:] == 255)     # white border
    assert np.all(bm[3:6, 3:27] == 0) and np.all(bm[3:27, 3:6] == 0)   # black border
    with pytest.raises(ValueError):
        tag_bitmap(587)
