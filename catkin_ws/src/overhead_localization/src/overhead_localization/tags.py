"""AprilTag tag36h11 bitmaps in the official orientation, made at run time from OpenCV's
dictionary (no ROS).

The printed tags are the official images (AprilRobotics apriltag-imgs, ``tag36h11/
tag36_11_<id:05d>.png``: 10 x 10 pixels, one cell each, a 1-cell white border around the
8-cell black square that holds the 6 x 6 data bits). A robot's forward direction is the image's
"up" (shared INTERFACE.md, "Roster, tags and camera").

OpenCV's ``aruco.generateImageMarker(DICT_APRILTAG_36h11, id, 8)`` draws the black square
without the white border and rotated by 180 degrees against the official image (reference
overhead_localization.md section 3; checked pixel-exactly here for every id 0..586 on
opencv-python-headless 4.10.0.84: a 180-degree rotation, no flip, no transpose; see NOTES.md).
So ``tag_bitmap`` rotates OpenCV's drawing back and adds the white border, and the detector
(``detect.py``) reorders OpenCV's corners the same way.
"""
import numpy as np

TAG36H11_IDS = 587        # codes in the family (tag36h11.c)
TAG36H11_CELLS = 10       # cells across the official image, white border included
BLACK_CELLS = 8           # cells across the black square (the tag "size" s spans these)
OPENCV_ROTATION_DEG = 180  # OpenCV's drawing = the official image rotated by this (CCW)


def _cv2():
    import cv2   # imported here so that the geometry modules work without OpenCV
    return cv2


def opencv_dictionary():
    """OpenCV's tag36h11 dictionary (cv2.aruco.DICT_APRILTAG_36h11)."""
    cv2 = _cv2()
    return cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)


def tag_bitmap(tag_id, cell_px=1):
    """The official tag36h11 image of ``tag_id`` as uint8 (0 black, 255 white), white border
    included: (10 cell_px) x (10 cell_px) pixels, rows top to bottom as the PNG shows them, so
    that row 0 is the tag's front (the robot's forward side)."""
    if not 0 <= int(tag_id) < TAG36H11_IDS:
        raise ValueError('tag36h11 id %r is outside 0..%d' % (tag_id, TAG36H11_IDS - 1))
    cv2 = _cv2()
    black = cv2.aruco.generateImageMarker(opencv_dictionary(), int(tag_id), BLACK_CELLS,
                                          borderBits=1)
    official = np.rot90(black, k=-OPENCV_ROTATION_DEG // 90)   # undo OpenCV's rotation
    full = np.full((TAG36H11_CELLS, TAG36H11_CELLS), 255, np.uint8)
    full[1:-1, 1:-1] = official
    if cell_px != 1:
        full = np.kron(full, np.ones((int(cell_px), int(cell_px)), np.uint8))
    return np.ascontiguousarray(full)


def official_png_name(tag_id):
    """The file name of ``tag_id`` in apriltag-imgs/tag36h11."""
    return 'tag36_11_%05d.png' % int(tag_id)
