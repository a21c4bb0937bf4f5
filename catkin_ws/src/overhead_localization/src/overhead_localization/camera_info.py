"""Intrinsics and distortion from a ROS CameraInfo (message fields or the camera_calibration_
parsers YAML file), corner undistortion, and mono8 / bgr8 Image data to a numpy grey image
(no ROS, no cv_bridge: it breaks against this numpy; reference overhead_localization.md
section 8.1).

CameraInfo's ``K`` is the row-major 3 x 3 camera matrix of the raw (distorted) image and ``D``
its distortion coefficients: ``plumb_bob`` (k1, k2, p1, p2, k3) and ``rational_polynomial``
(8 coefficients) are OpenCV's own models. An empty D means no distortion.

Pixel convention: ROS CameraInfo and OpenCV both put pixel centres at integer coordinates
(camera.py); the detector's corners use it too (detect.py shifts the AprilTag library's
corners by -0.5 px), so corners go into cv2.undistortPoints unshifted. Undistorted corners come
out in the same convention with the same K (``P = K``, reference 8.3: "Undistort corners
(cv2.undistortPoints(..., P=K))"), ready for camera.PinholeCamera, which has no distortion.

This module lives apart from camera.py so that the pinhole model stays free of OpenCV and of
any distortion model.
"""
import numpy as np

from .camera import Intrinsics

DISTORTION_MODELS = {'plumb_bob': (5,), 'rational_polynomial': (8,)}


def _cv2():
    import cv2
    return cv2


def intrinsics_from_camera_info(K, D, width, height, distortion_model='plumb_bob'):
    """(Intrinsics, D as a float array) from CameraInfo fields: K (9 numbers, row-major, or
    3 x 3), D (plumb_bob: 5 numbers; rational_polynomial: 8; empty: none, given as 5 zeros),
    the image width and height [px]. Raises ValueError naming the field that is wrong."""
    Km = np.asarray(K, dtype=float)
    if Km.size != 9:
        raise ValueError('camera_info K must have 9 numbers (3 x 3, row-major), not %d'
                         % Km.size)
    Km = Km.reshape(3, 3)
    if not np.all(np.isfinite(Km)):
        raise ValueError('camera_info K has a non-finite entry: %s' % Km.tolist())
    if np.all(Km == 0):
        raise ValueError('camera_info K is all zeros: the camera is not calibrated (run '
                         'camera_calibration, or give a camera_info YAML file)')
    if abs(Km[0, 1]) > 1e-9 * abs(Km[0, 0]):
        raise ValueError('camera_info K has a skew K[0][1] = %g; only zero skew is supported'
                         % Km[0, 1])
    if Km[1, 0] != 0 or Km[2, 0] != 0 or Km[2, 1] != 0 or Km[2, 2] != 1:
        raise ValueError('camera_info K must be [fx 0 cx; 0 fy cy; 0 0 1], got %s (is it '
                         'column-major? CameraInfo.K is row-major)' % Km.tolist())
    model = distortion_model or 'plumb_bob'
    Dv = np.asarray([] if D is None else D, dtype=float).ravel()
    if model not in DISTORTION_MODELS:
        raise ValueError('camera_info distortion_model %r is not supported (only %s): '
                         'rectify the image first and give the rectified camera_info'
                         % (model, ', '.join(sorted(DISTORTION_MODELS))))
    if Dv.size == 0:
        Dv = np.zeros(5)
    elif Dv.size not in DISTORTION_MODELS[model]:
        raise ValueError('camera_info D has %d coefficients; %s takes %s'
                         % (Dv.size, model, ' or '.join(map(str, DISTORTION_MODELS[model]))))
    if not np.all(np.isfinite(Dv)):
        raise ValueError('camera_info D has a non-finite entry: %s' % Dv.tolist())
    intr = Intrinsics(float(Km[0, 0]), float(Km[1, 1]), float(Km[0, 2]), float(Km[1, 2]),
                      int(width), int(height))
    return intr, Dv


def load_camera_info_yaml(path):
    """(Intrinsics, D) from a camera_calibration_parsers YAML file (image_width, image_height,
    camera_name, camera_matrix {rows, cols, data}, distortion_model, distortion_coefficients
    {rows, cols, data}, ...). Raises ValueError naming the file and the missing key."""
    import yaml
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as e:
        raise ValueError('%s: not valid YAML: %s' % (path, e))
    if not isinstance(doc, dict):
        raise ValueError('%s: a camera_info YAML file is a mapping (image_width, image_height, '
                         'camera_matrix, distortion_coefficients, ...)' % path)
    try:
        width, height = doc['image_width'], doc['image_height']
        K = doc['camera_matrix']['data']
        D = (doc.get('distortion_coefficients') or {}).get('data', [])
    except (KeyError, TypeError) as e:
        raise ValueError('%s: camera_info key %s missing (the camera_calibration_parsers '
                         'format: image_width, image_height, camera_matrix: {rows, cols, '
                         'data}, distortion_coefficients: {rows, cols, data})' % (path, e))
    try:
        return intrinsics_from_camera_info(K, D, width, height,
                                           doc.get('distortion_model', 'plumb_bob'))
    except (ValueError, TypeError) as e:
        raise ValueError('%s: %s' % (path, e))


def has_distortion(D):
    return D is not None and bool(np.any(np.asarray(D, dtype=float) != 0))


def distort_pixels(pixels, K, D):
    """Ideal (undistorted) pixels (N x 2) to where the distorted camera sees them (N x 2)."""
    uv = np.asarray(pixels, dtype=float).reshape(-1, 2)
    if not has_distortion(D):
        return uv.copy()
    Km = np.asarray(K, dtype=float).reshape(3, 3)
    xn = np.column_stack([(uv[:, 0] - Km[0, 2]) / Km[0, 0], (uv[:, 1] - Km[1, 2]) / Km[1, 1],
                          np.ones(len(uv))])
    cv2 = _cv2()
    out, _ = cv2.projectPoints(xn.reshape(-1, 1, 3), np.zeros(3), np.zeros(3), Km,
                               np.asarray(D, dtype=float))
    return out.reshape(-1, 2)


def undistort_pixels(pixels, K, D):
    """Pixels of the raw image (N x 2, centres at integers) to the ideal pinhole camera of the
    same K (N x 2): cv2.undistortPointsIter with P = K, iterated to 1e-9 (the default 5
    iterations of cv2.undistortPoints leave up to ~0.1 px at the corners of a wide lens)."""
    uv = np.asarray(pixels, dtype=float).reshape(-1, 2)
    if not has_distortion(D):
        return uv.copy()
    cv2 = _cv2()
    Km = np.asarray(K, dtype=float).reshape(3, 3)
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 50, 1e-9)
    out = cv2.undistortPointsIter(uv.reshape(-1, 1, 2), Km, np.asarray(D, dtype=float), None,
                                  Km, crit)
    return out.reshape(-1, 2)


def gray_from_image(encoding, width, height, step, data):
    """A sensor_msgs/Image's fields (mono8, bgr8, rgb8, bgra8 or rgba8) to a mono8 numpy image
    (height x width uint8), without cv_bridge. Raises ValueError for another encoding."""
    channels = {'mono8': 1, '8UC1': 1, 'bgr8': 3, 'rgb8': 3, 'bgra8': 4, 'rgba8': 4}
    n = channels.get(encoding)
    if n is None:
        raise ValueError('image encoding %r is not supported: publish mono8 or bgr8 (e.g. '
                         'set the camera driver\'s pixel format)' % (encoding,))
    width, height, step = int(width), int(height), int(step)
    if step < width * n or len(data) < step * height:
        raise ValueError('image of %d x %d %s: step %d and %d bytes of data do not fit'
                         % (width, height, encoding, step, len(data)))
    buf = np.frombuffer(data, dtype=np.uint8, count=step * height).reshape(height, step)
    px = buf[:, :width * n]
    if n == 1:
        return np.ascontiguousarray(px)
    px = px.reshape(height, width, n).astype(np.float32)
    b, r = (0, 2) if encoding.startswith('bgr') else (2, 0)
    grey = 0.299 * px[..., r] + 0.587 * px[..., 1] + 0.114 * px[..., b]   # as cv2.cvtColor
    return np.clip(np.rint(grey), 0, 255).astype(np.uint8)

