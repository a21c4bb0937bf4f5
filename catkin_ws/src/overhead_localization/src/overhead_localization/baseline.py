"""What apriltag_ros and ar_track_alvar users get, for benchmark comparison only (no ROS): one
6-DoF PnP solution per tag and the yaw read from its 3-D Euler angles.

Reference overhead_localization.md section 1 ("How it estimates pose", apriltag_ros
src/common_functions.cpp): cv::solvePnP with the default flags (SOLVEPNP_ITERATIVE, Levenberg-
Marquardt from a homography start) on the tag's 4 corners, one solution kept, nothing done about
the planar ambiguity; the tag frame has x to the tag's right, y to its top (the printed image's
"up", the robot's forward) and z out of the tag, towards the camera; object points (-s, -s),
(s, -s), (s, s), (-s, s) for the image's bottom-left, bottom-right, top-right, top-left corners.
Section 7: "Iterative PnP + Euler yaw (what apriltag_ros and alvar users effectively do)".

The user's side: the tag pose is put in ``world`` with the camera's pose, R_world_tag =
R_world_camera R_camera_tag, and the yaw taken from the Euler angles of that rotation
(tf.transformations.euler_from_quaternion, axes 'sxyz': R = Rz(yaw) Ry(pitch) Rx(roll)). The
robot's forward is the tag's +y, so heading = yaw + 90 degrees (the fixed offset such a user
configures). Position: the tag origin's x, y in ``world``.
"""
import math
from dataclasses import dataclass

import numpy as np

from .pose import BL, BR, TL, TR, wrap_angle


@dataclass(frozen=True)
class BaselinePose:
    """x, y, z [m] of the tag origin and roll, pitch, yaw [rad] of the tag frame in ``world``
    ('sxyz' Euler angles), and theta [rad] = yaw + 90 deg, the robot's heading."""
    x: float
    y: float
    z: float
    roll: float
    pitch: float
    yaw: float
    theta: float


def euler_sxyz(R):
    """(roll, pitch, yaw) [rad] with R = Rz(yaw) Ry(pitch) Rx(roll) (tf's 'sxyz')."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) > 1e-9:
        return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])
    return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0


def baseline_pose(camera, corners_px, tag_size, D=None):
    """The BaselinePose of a tag of black-square edge tag_size [m] from its image corners
    (4 x 2 px, official TL TR BR BL, pixel centres at integers) seen by camera
    (camera.PinholeCamera: K and its pose in ``world``), with the distortion D (None: none)."""
    import cv2
    s = tag_size / 2.0
    obj = np.array([[-s, -s, 0.0], [s, -s, 0.0], [s, s, 0.0], [-s, s, 0.0]])
    c = np.asarray(corners_px, dtype=float).reshape(4, 2)
    img = c[[BL, BR, TR, TL]]
    Dv = np.zeros(5) if D is None else np.asarray(D, dtype=float)
    ok, rvec, tvec = cv2.solvePnP(obj, img, camera.K, Dv)     # SOLVEPNP_ITERATIVE
    if not ok:
        return None
    R_ct = cv2.Rodrigues(rvec)[0]
    R_wt = camera.R @ R_ct
    p = camera.C + camera.R @ tvec.ravel()
    roll, pitch, yaw = euler_sxyz(R_wt)
    return BaselinePose(float(p[0]), float(p[1]), float(p[2]), roll, pitch, yaw,
                        wrap_angle(yaw + math.pi / 2))
