"""A pinhole camera over the floor: projection of points, back-projection of pixels to the
plane z = h (the floor-plane method, reference overhead_localization.md sections 5 and 8.3), and
the plane homography (no ROS).

Frames: ``world`` has z up, the floor at z = 0, metres. The camera's optical frame has x right,
y down, z forward (OpenCV, ROS ``overhead_camera``). ``rotation`` is R_world_camera (its columns
are the camera's axes in ``world``), ``position`` the optical centre in ``world``.

Pixel convention (OpenCV's, and ROS CameraInfo's K): pixel centres sit at integer coordinates,
pixel (0, 0) covers [-0.5, 0.5] x [-0.5, 0.5], so a W x H image spans [-0.5, W - 0.5] and its
centre is ((W - 1) / 2, (H - 1) / 2). Points are undistorted (rectified image, or corners passed
through cv2.undistortPoints(..., P=K) first); there is no distortion model here.

A point P in ``world`` maps to pixel (u, v) with p_c = R^T (P - C), u = fx x_c / z_c + cx,
v = fy y_c / z_c + cy. A pixel's ray is d = R [(u - cx) / fx, (v - cy) / fy, 1]; it meets the
plane z = h at P = C + d (h - C_z) / d_z. For a plane z = h the map from (x, y) to pixels is the
homography H_h = K [r1' r2' r3' h + t'] with R' = R^T, t' = -R^T C (reference 8.3).
"""
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Intrinsics:
    """fx, fy, cx, cy [px] and the image size [px] (pixel centres at integers)."""
    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    def __post_init__(self):
        for name in ('fx', 'fy', 'width', 'height'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError('intrinsics: %s = %r must be a finite number > 0' % (name, value))

    @classmethod
    def centred(cls, width, height, f):
        """Square pixels of focal length f [px], principal point at the image centre."""
        return cls(float(f), float(f), (width - 1) / 2.0, (height - 1) / 2.0,
                   int(width), int(height))

    @property
    def K(self):
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# Looking straight down: image right = world +x, image down = world -y (a map view, north up).
R_LOOKING_DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


class PinholeCamera:
    """Intrinsics plus the camera's pose in ``world`` (R_world_camera, optical centre)."""

    def __init__(self, intrinsics, rotation=R_LOOKING_DOWN, position=(0.0, 0.0, 2.0)):
        R = np.asarray(rotation, dtype=float)
        if R.shape != (3, 3) or not np.allclose(R @ R.T, np.eye(3), atol=1e-9) \
                or np.linalg.det(R) < 0:
            raise ValueError('camera rotation must be a 3x3 rotation matrix')
        self.intrinsics = intrinsics
        self.R = R
        self.C = np.asarray(position, dtype=float).reshape(3)
        self.K = intrinsics.K
        self._plane_cache = {}

    @classmethod
    def overhead(cls, intrinsics, height, x=0.0, y=0.0, tilt_x_deg=0.0, tilt_y_deg=0.0,
                 yaw_deg=0.0):
        """A camera at (x, y, height) looking down, then turned about the world axes through
        its centre: by tilt_y about y, tilt_x about x, then yaw about z [deg] (right-handed:
        a positive tilt_x turns the optical axis towards +y, a positive tilt_y towards -x)."""
        R = rot_z(math.radians(yaw_deg)) @ rot_x(math.radians(tilt_x_deg)) \
            @ rot_y(math.radians(tilt_y_deg)) @ R_LOOKING_DOWN
        return cls(intrinsics, R, (x, y, height))

    @property
    def width(self):
        return self.intrinsics.width

    @property
    def height(self):
        return self.intrinsics.height

    def to_camera(self, points):
        """World points (N x 3) in the optical frame (N x 3)."""
        return (np.asarray(points, dtype=float).reshape(-1, 3) - self.C) @ self.R

    def project(self, points):
        """World points (N x 3) to pixels (N x 2); NaN for points not in front of the camera."""
        pc = self.to_camera(points)
        z = pc[:, 2]
        with np.errstate(divide='ignore', invalid='ignore'):
            uv = np.stack([self.intrinsics.fx * pc[:, 0] / z + self.intrinsics.cx,
                           self.intrinsics.fy * pc[:, 1] / z + self.intrinsics.cy], axis=1)
        uv[~(z > 0)] = np.nan
        return uv

    def rays(self, pixels):
        """Pixels (N x 2) to ray directions in ``world`` (N x 3, not normalised)."""
        uv = np.asarray(pixels, dtype=float).reshape(-1, 2)
        d = np.stack([(uv[:, 0] - self.intrinsics.cx) / self.intrinsics.fx,
                      (uv[:, 1] - self.intrinsics.cy) / self.intrinsics.fy,
                      np.ones(len(uv))], axis=1)
        return d @ self.R.T

    def backproject(self, pixels, h):
        """Pixels (N x 2) to their points on the plane z = h (N x 3); NaN where the ray misses
        the plane (parallel, or the plane behind the camera)."""
        d = self.rays(pixels)
        with np.errstate(divide='ignore', invalid='ignore'):
            s = (h - self.C[2]) / d[:, 2]
        s[~(s > 0)] = np.nan
        return self.C + s[:, None] * d

    def plane_homography(self, h):
        """H_h (3 x 3): plane z = h coordinates (x, y, 1) to homogeneous pixels."""
        Rt = self.R.T
        t = -Rt @ self.C
        return self.K @ np.column_stack([Rt[:, 0], Rt[:, 1], Rt[:, 2] * h + t])

    def image_to_plane(self, pixels, h):
        """Pixels (N x 2) to (x, y) on the plane z = h (N x 2) through H_h^-1, cached per h:
        the same points as backproject for pixels that see the plane."""
        key = float(h)
        Hinv = self._plane_cache.get(key)
        if Hinv is None:
            Hinv = np.linalg.inv(self.plane_homography(key))
            self._plane_cache[key] = Hinv
        uv = np.asarray(pixels, dtype=float).reshape(-1, 2)
        q = np.column_stack([uv, np.ones(len(uv))]) @ Hinv.T
        return q[:, :2] / q[:, 2:3]
