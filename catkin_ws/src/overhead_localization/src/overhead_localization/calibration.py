"""The overhead camera's pose in ``world`` from reference tags at known floor positions, and the
camera-pose YAML file the localization node reads (no ROS).

Reference overhead_localization.md section 8.3: "Calibrate camera-to-floor extrinsics once from
>= 4 floor reference tags at surveyed positions (solvePnP over all their corners)"; the issue's
"Calibration" item (intrinsics from camera_info, camera tilt handled); INTERFACE.md: "Floor
reference tags for calibration: a YAML list of {id, x, y, size} in world; the calibration
writes the camera's pose in world to a YAML file that the localization node reads".

Method: the reference tags are detected (detect.TagDetector, default refinement 'lines'); their
4 N raw corners (TL TR BR BL of the official image, pixel centres at integers) are matched to
their world corners (pose.tag_corners), and the pose is solved by cv2.solvePnP (SQPnP, a global
solver that needs no initial guess and handles any tilt) with the camera_info's K and D, then
refined by Levenberg-Marquardt on the reprojection error (cv2.solvePnPRefineLM). The
pose's standard deviations come from the Jacobian of the reprojection residuals (Gauss-Newton
covariance, sigma^2 (J^T J)^-1, sigma from the residuals).

Reference tags YAML (a list, or a mapping with the list under ``reference_tags``):

    - {id: 10, x: -1.20, y: 0.65, size: 0.10}              # m; size: the black square's edge
    - {id: 11, x: 1.20, y: 0.65, size: 0.10, theta_deg: 90} # the image's "up" along +y
    - {id: 12, x: 1.20, y: -0.65, size: 0.10, z: 0.002}     # z: height of its face [m]

``theta`` [rad] or ``theta_deg`` [deg] (default 0) is the direction of the printed image's "up"
in ``world``, as for a robot's tag (INTERFACE.md); ``z`` defaults to 0 (flat on the floor).

Camera pose in the YAML file and here: ``rotation`` = R_world_camera (columns: the optical
frame's x right, y down, z forward axes in ``world``), ``position`` = the optical centre in
``world`` [m]. As a TF transform that is ``world -> overhead_camera``.
"""
import datetime
import math
from dataclasses import dataclass, field

import numpy as np

from .camera import R_LOOKING_DOWN, Intrinsics, PinholeCamera, rot_x, rot_y, rot_z
from .pose import tag_corners
from .tags import TAG36H11_IDS

FRAME_ID = 'world'
CHILD_FRAME_ID = 'overhead_camera'
MIN_TAGS = 4
MIN_SPREAD_RATIO = 0.1       # second / first principal spread of the tag centres
DEFAULT_MAX_RMS_PX = 2.0   # [px]; about 0.7 px per mm of survey error at 2 m, f = 1400 px
_REF_KEYS = {'id', 'x', 'y', 'size', 'theta', 'theta_deg', 'z'}


class CalibrationError(ValueError):
    """The calibration cannot give a trustworthy pose; the message says why and what to do."""


@dataclass(frozen=True)
class ReferenceTag:
    """A floor reference tag: id, centre x, y [m], black-square edge size [m], heading of the
    printed image's "up" theta [rad], height of its face z [m], all in ``world``."""
    id: int
    x: float
    y: float
    size: float
    theta: float = 0.0
    z: float = 0.0

    def corners(self):
        """World corners (4 x 3, official TL TR BR BL)."""
        return tag_corners(self.x, self.y, self.theta, self.size, self.z)


def _number(entry, key, where, default=None):
    value = entry.get(key, default)
    if value is None:
        raise ValueError('%s: key %r is missing (each reference tag needs id, x, y, size)'
                         % (where, key))
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value):
        raise ValueError('%s: %s = %r is not a finite number' % (where, key, value))
    return float(value)


def parse_reference_tags(doc, source='reference tags'):
    """[ReferenceTag] from the parsed YAML (a list of mappings, or {reference_tags: list}).
    Raises ValueError naming the entry and the key that is wrong."""
    if isinstance(doc, dict) and 'reference_tags' in doc:
        doc = doc['reference_tags']
    if not isinstance(doc, list) or not doc:
        raise ValueError('%s: expected a YAML list of {id, x, y, size} (optionally theta or '
                         'theta_deg, z), got %s' % (source, type(doc).__name__))
    tags, seen = [], {}
    for k, entry in enumerate(doc):
        where = '%s, entry %d' % (source, k)
        if not isinstance(entry, dict):
            raise ValueError('%s: expected a mapping {id, x, y, size}, got %r' % (where, entry))
        unknown = set(entry) - _REF_KEYS
        if unknown:
            raise ValueError('%s: unknown key(s) %s (known: %s)'
                             % (where, ', '.join(sorted(map(str, unknown))),
                                ', '.join(sorted(_REF_KEYS))))
        tag_id = entry.get('id')
        if isinstance(tag_id, bool) or not isinstance(tag_id, int) \
                or not 0 <= tag_id < TAG36H11_IDS:
            raise ValueError('%s: id %r must be a tag36h11 id, an integer in 0..%d'
                             % (where, tag_id, TAG36H11_IDS - 1))
        where = '%s (id %d)' % (where, tag_id)
        if tag_id in seen:
            raise ValueError('%s: id %d is listed twice (entries %d and %d)'
                             % (source, tag_id, seen[tag_id], k))
        seen[tag_id] = k
        if 'theta' in entry and 'theta_deg' in entry:
            raise ValueError('%s: give theta [rad] or theta_deg [deg], not both' % where)
        theta = _number(entry, 'theta', where, 0.0) if 'theta' in entry else \
            math.radians(_number(entry, 'theta_deg', where, 0.0))
        size = _number(entry, 'size', where)
        if size <= 0:
            raise ValueError('%s: size = %g m must be > 0 (the black square\'s edge)'
                             % (where, size))
        tags.append(ReferenceTag(tag_id, _number(entry, 'x', where), _number(entry, 'y', where),
                                 size, theta, _number(entry, 'z', where, 0.0)))
    for i, a in enumerate(tags):
        for b in tags[i + 1:]:
            if math.hypot(a.x - b.x, a.y - b.y) < (a.size + b.size) / math.sqrt(2.0):
                raise ValueError('%s: tags %d and %d overlap (centres %.3f m apart, sizes %g '
                                 'and %g m)' % (source, a.id, b.id,
                                               math.hypot(a.x - b.x, a.y - b.y), a.size,
                                               b.size))
    return tags


def load_reference_tags(path):
    """[ReferenceTag] from a reference tags YAML file (module docstring). Raises ValueError
    naming the file, the entry and the problem."""
    import yaml
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as e:
        raise ValueError('%s: not valid YAML: %s' % (path, e))
    return parse_reference_tags(doc, str(path))


def check_reference_layout(tags):
    """None when the tags' centres span an area (not one line, not one point); else the
    reason. With the centres on a line the camera's tilt about that line is poorly determined
    (only each tag's own corners constrain it)."""
    c = np.array([(t.x, t.y) for t in tags], dtype=float)
    if len(c) < 3:
        return 'only %d tag(s)' % len(c)
    s = np.linalg.svd(c - c.mean(axis=0), compute_uv=False) / math.sqrt(len(c))
    if s[1] < MIN_SPREAD_RATIO * s[0]:
        return ('the tags %s lie (almost) on one line (spreads %.3f m along it and %.3f m '
                'across, below %.0f %%): place them around the field of view, e.g. one near each '
                'corner of the image' % (sorted(t.id for t in tags), s[0], s[1],
                                          100 * MIN_SPREAD_RATIO))
    return None


@dataclass
class CameraPose:
    """The camera's pose in ``world``: rotation R_world_camera (3 x 3), position of the optical
    centre [m]; and the calibration's quality figures."""
    rotation: np.ndarray
    position: np.ndarray
    frame_id: str = FRAME_ID
    child_frame_id: str = CHILD_FRAME_ID
    reprojection_rms_px: float = float('nan')
    reprojection_max_px: float = float('nan')
    per_tag_rms_px: dict = field(default_factory=dict)
    position_std_m: tuple = ()
    rotation_std_deg: tuple = ()
    tags_used: tuple = ()
    tags_missing: tuple = ()
    intrinsics: Intrinsics = None
    distortion: tuple = ()

    def camera(self, intrinsics):
        """The PinholeCamera of these intrinsics at this pose."""
        return PinholeCamera(intrinsics, self.rotation, self.position)

    @property
    def tilt_deg(self):
        """Angle between the optical axis and straight down [deg]."""
        return math.degrees(math.acos(max(-1.0, min(1.0, -self.rotation[2, 2]))))

    def overhead_angles_deg(self):
        """(tilt_x, tilt_y, yaw) [deg] such that PinholeCamera.overhead(..., tilt_x_deg,
        tilt_y_deg, yaw_deg) has this rotation: R = Rz(yaw) Rx(tilt_x) Ry(tilt_y) R_down."""
        return overhead_angles_deg(self.rotation)


def overhead_angles_deg(R):
    """(tilt_x, tilt_y, yaw) [deg] of R_world_camera = Rz(yaw) Rx(tilt_x) Ry(tilt_y) R_down."""
    M = np.asarray(R, dtype=float) @ R_LOOKING_DOWN.T
    tx = math.asin(max(-1.0, min(1.0, M[2, 1])))
    ty = math.atan2(-M[2, 0], M[2, 2])
    yaw = math.atan2(-M[0, 1], M[1, 1])
    return math.degrees(tx), math.degrees(ty), math.degrees(yaw)


def rotation_from_overhead_angles_deg(tilt_x, tilt_y, yaw):
    return rot_z(math.radians(yaw)) @ rot_x(math.radians(tilt_x)) @ rot_y(math.radians(tilt_y)) \
        @ R_LOOKING_DOWN


def quaternion_from_matrix(R):
    """(x, y, z, w) of a rotation matrix, w >= 0."""
    R = np.asarray(R, dtype=float)
    t = np.trace(R)
    if t > 0:
        s = 2.0 * math.sqrt(t + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0] * 4
        q[i] = s / 4
        q[j] = (R[j, i] + R[i, j]) / s
        q[k] = (R[k, i] + R[i, k]) / s
        q[3] = (R[k, j] - R[j, k]) / s
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[3] >= 0 else -q


def matrix_from_quaternion(q):
    """Rotation matrix of a quaternion (x, y, z, w); raises ValueError if it is not unit."""
    x, y, z, w = (float(v) for v in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not abs(n - 1.0) < 1e-6:
        raise ValueError('orientation quaternion has norm %.9f, not 1' % n)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _cv2():
    import cv2
    return cv2


def _project(obj, R_wc, C, K, D):
    """World points (N x 3) to raw (distorted) pixels (N x 2) for the camera (R_wc, C)."""
    cv2 = _cv2()
    R_cw = R_wc.T
    rvec, _ = cv2.Rodrigues(R_cw)
    tvec = -R_cw @ C
    uv, _ = cv2.projectPoints(obj.reshape(-1, 1, 3), rvec, tvec, K, D)
    return uv.reshape(-1, 2)


def _skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _pose_covariance(obj, img, R_wc, C, K, D):
    """Covariance (6 x 6) of (C [m], small rotation about the world axes [rad]), the
    Gauss-Newton approximation sigma^2 (J^T J)^-1 with sigma^2 from the residuals."""
    cv2 = _cv2()
    r0 = (_project(obj, R_wc, C, K, D) - img).ravel()
    J = np.empty((r0.size, 6))
    eps = 1e-6
    for k in range(6):
        d = np.zeros(6)
        d[k] = eps
        Rk = cv2.Rodrigues(d[3:])[0] @ R_wc
        J[:, k] = ((_project(obj, Rk, C + d[:3], K, D) - img).ravel() - r0) / eps
    dof = max(r0.size - 6, 1)
    sigma2 = float(r0 @ r0) / dof
    return sigma2 * np.linalg.inv(J.T @ J)


def solve_camera_pose(world_points, image_points, K, D=None):
    """(R_world_camera, position [m]) from world points (N x 3) and their raw pixels (N x 2,
    centres at integers) with the camera matrix K and distortion D (plumb_bob), N >= 4 not all
    on a line: cv2.solvePnP SQPnP, then cv2.solvePnPRefineLM."""
    cv2 = _cv2()
    obj = np.ascontiguousarray(np.asarray(world_points, dtype=np.float64).reshape(-1, 1, 3))
    img = np.ascontiguousarray(np.asarray(image_points, dtype=np.float64).reshape(-1, 1, 2))
    Km = np.asarray(K, dtype=np.float64).reshape(3, 3)
    Dv = np.zeros(5) if D is None else np.asarray(D, dtype=np.float64).ravel()
    ok, rvec, tvec = cv2.solvePnP(obj, img, Km, Dv, flags=cv2.SOLVEPNP_SQPNP)
    if not ok:
        raise CalibrationError('cv2.solvePnP found no camera pose for these %d points'
                               % len(obj))
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-12)
    rvec, tvec = cv2.solvePnPRefineLM(obj, img, Km, Dv, rvec, tvec, crit)
    R_cw = cv2.Rodrigues(rvec)[0]
    return R_cw.T, -R_cw.T @ tvec.ravel()


def _rms(res):
    return float(math.sqrt(np.mean(np.sum(res ** 2, axis=-1)))) if len(res) else float('nan')


def calibrate_from_detections(detections, references, intrinsics, D=None,
                              max_rms_px=DEFAULT_MAX_RMS_PX):
    """The CameraPose from detections (detect.Detection list, raw corners) of the reference
    tags (ReferenceTag list) with the camera's Intrinsics and distortion D. Detections of other
    ids (robots) are ignored. Raises CalibrationError when fewer than 4 reference tags are seen
    (naming the missing ids), when the seen tags lie on a line, when the camera comes out below
    the tags, or when the reprojection RMS exceeds max_rms_px (naming the worst tags and, when
    a turned corner order fits, the likely theta error); max_rms_px None skips that check."""
    refs = {t.id: t for t in references}
    seen = {}
    for det in detections:
        if det.tag_id in refs:
            seen[det.tag_id] = np.asarray(det.corners, dtype=float).reshape(4, 2)
    missing = sorted(set(refs) - set(seen))
    if len(refs) < MIN_TAGS:
        raise CalibrationError('the reference tags file lists only %d tag(s) (%s); at least %d '
                               'are needed, spread over the field of view'
                               % (len(refs), ', '.join(map(str, sorted(refs))), MIN_TAGS))
    if len(seen) < MIN_TAGS:
        raise CalibrationError(
            'only %d of the %d reference tags seen (%s); at least %d are needed. Missing: %s. '
            'Check that they are in the image, lit, flat, and that their ids and sizes match '
            'the reference tags file.'
            % (len(seen), len(refs), ', '.join(map(str, sorted(seen))) or 'none', MIN_TAGS,
               ', '.join(map(str, missing))))
    used = [refs[i] for i in sorted(seen)]
    reason = check_reference_layout(used)
    if reason is not None:
        raise CalibrationError('degenerate reference set: %s%s' % (
            reason, '' if not missing else ' (not seen: %s)' % ', '.join(map(str, missing))))
    K = intrinsics.K
    Dv = np.zeros(5) if D is None else np.asarray(D, dtype=float).ravel()
    obj = np.concatenate([t.corners() for t in used])
    img = np.concatenate([seen[t.id] for t in used])
    R_wc, C = solve_camera_pose(obj, img, K, Dv)
    top = max(t.z for t in used)
    if not C[2] > top or not R_wc[2, 2] < 0:
        raise CalibrationError(
            'the solved camera is at z = %.3f m, looking %s: not above the reference tags. '
            'Check the tags\' x and y (world is right-handed, z up: is the y axis mirrored?)'
            % (C[2], 'down' if R_wc[2, 2] < 0 else 'up'))
    res = (_project(obj, R_wc, C, K, Dv) - img).reshape(-1, 4, 2)
    per_tag = {t.id: _rms(res[k]) for k, t in enumerate(used)}
    rms = _rms(res.reshape(-1, 2))
    if max_rms_px is not None and not rms <= max_rms_px:
        raise CalibrationError('reprojection RMS %.2f px is above %.2f px: %s'
                               % (rms, max_rms_px, _diagnose(per_tag, used, seen, R_wc, C, K,
                                                             Dv)))
    cov = _pose_covariance(obj, img, R_wc, C, K, Dv)
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    return CameraPose(R_wc, C, reprojection_rms_px=rms,
                      reprojection_max_px=float(np.max(np.hypot(res[..., 0], res[..., 1]))),
                      per_tag_rms_px=per_tag, position_std_m=tuple(std[:3]),
                      rotation_std_deg=tuple(np.degrees(std[3:])),
                      tags_used=tuple(t.id for t in used), tags_missing=tuple(missing),
                      intrinsics=intrinsics,
                      distortion=tuple(float(d) for d in Dv))


def _diagnose(per_tag, used, seen, R_wc, C, K, D):
    """Which reference tags do not fit, and whether a theta turned by 90 / 180 / 270 degrees
    would make one fit (its corner order rolled)."""
    worst = sorted(per_tag, key=per_tag.get, reverse=True)
    median = float(np.median(list(per_tag.values())))
    parts = []
    for tag_id in worst[:3]:
        if per_tag[tag_id] < 3 * median and per_tag[tag_id] < 1.0:
            break
        t = next(u for u in used if u.id == tag_id)
        text = 'tag %d is %.2f px off' % (tag_id, per_tag[tag_id])
        for k, turn in ((1, -90), (2, 180), (3, 90)):
            # theta + turn deg lists the same corners rolled by -k (pose.tag_corners)
            rolled = _rms(_project(np.roll(t.corners(), -k, axis=0), R_wc, C, K, D)
                          - seen[tag_id])
            if rolled < 0.25 * per_tag[tag_id]:
                text += ' (it fits with its theta turned by %+d deg: is its theta wrong?)' \
                    % turn
                break
        parts.append(text)
    if not parts:
        return ('all tags are off alike (median %.2f px): check the camera_info (K, D, image '
                'size) and the tags\' sizes' % median)
    return '; '.join(parts) + ' (median of the tags %.2f px): check their x, y, theta and ' \
        'size in the reference tags file' % median


def calibrate_image(gray, references, intrinsics, D=None, detector=None,
                    max_rms_px=DEFAULT_MAX_RMS_PX):
    """The CameraPose from a mono8 image (H x W uint8, raw: distortion D) of the reference
    tags: detect.TagDetector (default refinement 'lines') then calibrate_from_detections."""
    if gray.shape[:2] != (intrinsics.height, intrinsics.width):
        raise CalibrationError('the image is %d x %d px but the camera_info says %d x %d: '
                               'give the camera_info of this camera and resolution'
                               % (gray.shape[1], gray.shape[0], intrinsics.width,
                                  intrinsics.height))
    if detector is None:
        from .detect import TagDetector
        detector = TagDetector('lines')
    return calibrate_from_detections(detector.detect(gray), references, intrinsics, D,
                                     max_rms_px)


# ---------------------------------------------------------------------------------------------
# The camera-pose YAML file

def _f(v, digits=9):
    return ('%.*f' % (digits, v)).rstrip('0').rstrip('.') if math.isfinite(v) else '.nan'


def format_camera_pose(pose, source=''):
    """The camera-pose YAML text (see write_camera_pose)."""
    R, C = pose.rotation, pose.position
    q = quaternion_from_matrix(R)
    tx, ty, yaw = overhead_angles_deg(R)
    lines = [
        '# The overhead camera\'s pose in world (overhead_localization calibrate%s).' % (
            ', ' + source if source else ''),
        '# The TF transform %s -> %s: position = the optical centre in %s [m];'
        % (pose.frame_id, pose.child_frame_id, pose.frame_id),
        '# orientation = quaternion (x, y, z, w) of R_%s_camera, whose columns are the optical'
        % pose.frame_id,
        '# frame\'s axes (x right, y down, z forward) in %s (z up). rotation_matrix: the same,'
        % pose.frame_id,
        '# row-major. overhead_deg: the same as PinholeCamera.overhead angles',
        '# (R = Rz(yaw) Rx(tilt_x) Ry(tilt_y) R_down), for reading (and for writing by hand).',
        'frame_id: %s' % pose.frame_id,
        'child_frame_id: %s' % pose.child_frame_id,
        'units: {position: m, angles: deg, reprojection: px}',
        'position: {x: %s, y: %s, z: %s}' % tuple(_f(v) for v in C),
        'orientation: {x: %s, y: %s, z: %s, w: %s}' % tuple(_f(v, 12) for v in q),
        'rotation_matrix: [%s]' % ', '.join('[%s]' % ', '.join(_f(v, 12) for v in r) for r in R),
        'overhead_deg: {tilt_x: %s, tilt_y: %s, yaw: %s}  # tilt from straight down: %s deg'
        % (_f(tx, 6), _f(ty, 6), _f(yaw, 6), _f(pose.tilt_deg, 6)),
        '# quality: RMS and max distance [px] between the detected corners and the reference',
        '# tags\' corners reprojected; std: 1-sigma of the pose from the residuals.',
        'reprojection_rms_px: %s' % _f(pose.reprojection_rms_px, 4),
        'reprojection_max_px: %s' % _f(pose.reprojection_max_px, 4),
        'per_tag_rms_px: {%s}' % ', '.join('%d: %s' % (k, _f(v, 4))
                                           for k, v in sorted(pose.per_tag_rms_px.items())),
        'reference_tags_used: [%s]' % ', '.join(str(i) for i in pose.tags_used),
        'reference_tags_not_seen: [%s]' % ', '.join(str(i) for i in pose.tags_missing),
    ]
    if pose.position_std_m:
        lines.append('position_std_m: [%s]' % ', '.join(_f(v, 6) for v in pose.position_std_m))
        lines.append('rotation_std_deg: [%s]  # about world x, y, z'
                     % ', '.join(_f(v, 5) for v in pose.rotation_std_deg))
    if pose.intrinsics is not None:
        i = pose.intrinsics
        lines.append('intrinsics: {width: %d, height: %d, fx: %s, fy: %s, cx: %s, cy: %s, '
                     'D: [%s]}' % (i.width, i.height, _f(i.fx, 6), _f(i.fy, 6), _f(i.cx, 6),
                                   _f(i.cy, 6), ', '.join(_f(d, 9) for d in pose.distortion)))
    lines.append('created: %s' % datetime.datetime.now(datetime.timezone.utc).strftime(
        '%Y-%m-%dT%H:%M:%SZ'))
    return '\n'.join(lines) + '\n'


def write_camera_pose(path, pose, source=''):
    """Write the camera-pose YAML file: frame_id (world), child_frame_id (overhead_camera),
    units, position {x, y, z} [m], orientation {x, y, z, w}, rotation_matrix, overhead_deg
    {tilt_x, tilt_y, yaw}, reprojection_rms_px and the other quality figures, the intrinsics it
    was solved with, and the time."""
    text = format_camera_pose(pose, source)
    with open(path, 'w') as f:
        f.write(text)
    return text


def _vector(doc, key, names, path):
    v = doc.get(key)
    if not isinstance(v, dict) or set(v) != set(names):
        raise ValueError('%s: %s must be a mapping {%s}' % (path, key, ', '.join(names)))
    out = []
    for n in names:
        x = v[n]
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise ValueError('%s: %s.%s = %r is not a finite number' % (path, key, n, x))
        out.append(float(x))
    return np.array(out)


def parse_camera_pose(doc, path='camera pose'):
    """CameraPose from the parsed camera-pose YAML. The rotation is the orientation quaternion,
    or rotation_matrix, or overhead_deg {tilt_x, tilt_y, yaw} (by hand), checked against each
    other when several are given. Raises ValueError naming the key."""
    if not isinstance(doc, dict):
        raise ValueError('%s: a camera pose file is a mapping (frame_id, position, '
                         'orientation, ...)' % path)
    frame = doc.get('frame_id', FRAME_ID)
    if frame != FRAME_ID:
        raise ValueError('%s: frame_id is %r; the localization works in %r'
                         % (path, frame, FRAME_ID))
    child = doc.get('child_frame_id', CHILD_FRAME_ID)
    if 'position' not in doc:
        raise ValueError('%s: position {x, y, z} [m] of the camera in world is missing' % path)
    C = _vector(doc, 'position', 'xyz', path)
    rotations = []
    if 'orientation' in doc:
        rotations.append(('orientation', matrix_from_quaternion(
            _vector(doc, 'orientation', 'xyzw', path))))
    if 'rotation_matrix' in doc:
        try:
            R = np.array(doc['rotation_matrix'], dtype=float).reshape(3, 3)
        except (TypeError, ValueError):
            raise ValueError('%s: rotation_matrix must be 3 rows of 3 numbers' % path)
        if not np.allclose(R @ R.T, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
            raise ValueError('%s: rotation_matrix is not a rotation' % path)
        rotations.append(('rotation_matrix', R))
    if 'overhead_deg' in doc:
        a = _vector(doc, 'overhead_deg', ('tilt_x', 'tilt_y', 'yaw'), path)
        rotations.append(('overhead_deg', rotation_from_overhead_angles_deg(*a)))
    if not rotations:
        raise ValueError('%s: the camera\'s rotation is missing: give orientation {x, y, z, w} '
                         '(R_world_camera), rotation_matrix, or overhead_deg {tilt_x, tilt_y, '
                         'yaw}' % path)
    name0, R = rotations[0]
    for name, Rk in rotations[1:]:
        angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R.T @ Rk) - 1) / 2))))
        if angle > 1e-4:
            raise ValueError('%s: %s and %s disagree by %.4f deg; give one of them'
                             % (path, name0, name, angle))
    if C[2] <= 0 or R[2, 2] >= 0:
        raise ValueError('%s: the camera must be above the floor (position.z = %g m) and look '
                         'down (optical axis z component %.3f)' % (path, C[2], R[2, 2]))
    # the rotations are checked to 1e-6: make R exactly orthonormal
    u, _, vt = np.linalg.svd(R)
    R = u @ vt
    intr = None
    i = doc.get('intrinsics')
    if isinstance(i, dict):
        try:
            intr = Intrinsics(float(i['fx']), float(i['fy']), float(i['cx']), float(i['cy']),
                              int(i['width']), int(i['height']))
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError('%s: intrinsics: %s' % (path, e))
    per_tag = doc.get('per_tag_rms_px') or {}
    return CameraPose(R, C, frame, child,
                      reprojection_rms_px=float(doc.get('reprojection_rms_px', float('nan'))),
                      reprojection_max_px=float(doc.get('reprojection_max_px', float('nan'))),
                      per_tag_rms_px={int(k): float(v) for k, v in per_tag.items()},
                      position_std_m=tuple(doc.get('position_std_m') or ()),
                      rotation_std_deg=tuple(doc.get('rotation_std_deg') or ()),
                      tags_used=tuple(doc.get('reference_tags_used') or ()),
                      tags_missing=tuple(doc.get('reference_tags_not_seen') or ()),
                      intrinsics=intr,
                      distortion=tuple((i or {}).get('D') or ()) if isinstance(i, dict) else ())


def load_camera_pose(path, intrinsics=None, intrinsics_tolerance=0.005):
    """The camera pose from its YAML file: a CameraPose (rotation R_world_camera, position
    [m], quality figures), or, given Intrinsics, the PinholeCamera at that pose. With
    intrinsics, a file that records other intrinsics (focal length or principal point off by
    more than intrinsics_tolerance of the focal length, or another image size) is refused: the
    pose was solved for another calibration or resolution. Raises ValueError naming the file
    and the problem."""
    import yaml
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as e:
        raise ValueError('%s: not valid YAML: %s' % (path, e))
    pose = parse_camera_pose(doc, str(path))
    if intrinsics is None:
        return pose
    rec = pose.intrinsics
    if rec is not None and intrinsics_tolerance is not None:
        if (rec.width, rec.height) != (intrinsics.width, intrinsics.height):
            raise ValueError('%s: calibrated at %d x %d px, the camera now gives %d x %d: run '
                             'the calibration again at this resolution'
                             % (path, rec.width, rec.height, intrinsics.width,
                                intrinsics.height))
        off = max(abs(rec.fx - intrinsics.fx), abs(rec.fy - intrinsics.fy),
                  abs(rec.cx - intrinsics.cx), abs(rec.cy - intrinsics.cy))
        if off > intrinsics_tolerance * intrinsics.fx:
            raise ValueError('%s: calibrated with fx %.1f fy %.1f cx %.1f cy %.1f px, the '
                             'camera_info now says fx %.1f fy %.1f cx %.1f cy %.1f: run the '
                             'calibration again' % (path, rec.fx, rec.fy, rec.cx, rec.cy,
                                                    intrinsics.fx, intrinsics.fy,
                                                    intrinsics.cx, intrinsics.cy))
    return pose.camera(intrinsics)


def calibrate_files(image_path, camera_info_path, references_path, out_path,
                    refinement='lines', max_rms_px=DEFAULT_MAX_RMS_PX):
    """File mode of nodes/calibrate: read the image (any format cv2.imread reads, made grey),
    the camera_info YAML and the reference tags YAML, calibrate, write the camera-pose YAML.
    Returns the CameraPose. Raises ValueError (CalibrationError) with the reason."""
    from .camera_info import load_camera_info_yaml
    from .detect import TagDetector
    cv2 = _cv2()
    intrinsics, D = load_camera_info_yaml(camera_info_path)
    references = load_reference_tags(references_path)
    gray = cv2.imread(str(image_path), cv2.IMREAD_GRAYSCALE)
    if gray is None:
        raise ValueError('%s: cannot read this image (missing, or not an image format OpenCV '
                         'reads)' % image_path)
    pose = calibrate_image(gray, references, intrinsics, D, TagDetector(refinement),
                           max_rms_px)
    write_camera_pose(out_path, pose, 'image %s' % image_path)
    return pose
