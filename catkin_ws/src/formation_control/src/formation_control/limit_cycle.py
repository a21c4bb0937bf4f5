"""Limit-cycle obstacle avoidance (thesis sections 3.5 - 3.6, eq. 3.13 - 3.19, Algorithms 1 - 2).

The limit-cycle vector field around an obstacle centred at (xo, yo), with xs = x - xo,
ys = y - yo, r^2 = xs^2 + ys^2 (Kim & Kim 2003; Adouane 2009, the thesis's [20, 21]):

    xs' =  s ys + xs (Rc^2 - r^2)                                   (eq. 3.13, printed)
    ys' = -s xs + ys (Rc^2 - r^2)                                   (eq. 3.14, printed)

s = +1 turns clockwise, s = -1 counter-clockwise. Orientation control (eq. 3.15 - 3.16 and the
input of [21]): thd = atan2(ys', xs'), the = wrap(thd - th), w = thd' + k the, with a constant
nominal v. The region of influence and the cycle (eq. 3.17 - 3.19):

    Dj = sqrt(xs^2 + ys^2),  Ri = Ro + Rr + delta,  Rc = Ri - eps_c,  0 < eps_c < delta.

Two field forms (``limit_cycle_field``)
-----------------------------------------
* ``'printed'``: eq. 3.13 - 3.14 as printed, with an optional radial gain g on the radial term
  (g = 1 is the thesis). The ratio radial/tangential is (Rc^2 - r^2) [m^2] against 1: the field is
  not scale-free. At the thesis's test radius Rc = 1 m it converges; with Rc = 0.1 - 0.4 m the
  radial term is 1e-3 - 1e-1, the field is nearly tangent everywhere and a robot keeps orbiting
  near the radius where it entered (docs/thesis_model.md section 7): at the e-puck2 scale the
  approach time constant is ~80 s.
* ``'normalised'`` (default): xs' = s ys + g xs (1 - r^2 / Rc^2), ys' = -s xs + g ys (1 - r^2/Rc^2).
  The radial/tangential ratio g (1 - rho^2), rho = r / Rc, is dimensionless, so the phase portrait
  is the thesis's Fig. 3.3 scaled to Rc at any robot size: a robot following the field at speed v
  converges to the cycle at the rate ~2 g v / Rc, and enters it from Ri at atan(g (rho^2 - 1))
  (~15 deg with the defaults). It equals the printed form with the radial gain g / Rc^2, so
  "a gain on the radial term" and "the normalised form" are the same fix; the normalised
  parametrisation is kept because its gain means the same thing at every scale. Default g = 1.

thd' is analytic: thd' = (fx dfy - fy dfx) / (fx^2 + fy^2) with (dfx, dfy) = J (x', y') and
(x', y') = v (cos th, sin th), the robot's own motion (eq. 3.2) with the obstacle at rest. A
moving obstacle (kind 'robot') is handled by re-centring the field each tick; its velocity is
not fed forward.

Selection logic
---------------
``literal=True`` reproduces the printed algorithm, the baseline: nearest obstacle only (least Dj,
eq. 3.17); counter-clockwise only (s = -1, "we are dealing with dynamic obstacles"); Algorithm 2
(avoid while Dj <= Ri) with Algorithm 1's escape: the signs (sgn xs, sgn ys) are recorded on
entering the region and the obstacle counts as avoided when BOTH signs differ from the recorded
ones (sgn 0 = +1); the record is cleared when the robot leaves Ri. The field form defaults to
'printed' in this mode.

The default (``literal=False``) keeps the field, the orientation control, the region Ri and the
cycle Rc, and changes the decisions (docs/thesis_model.md section 7, last note):

* Capture (only when the obstacle matters): obstacle j captures the robot when Dj <= Ri AND the
  robot is closing on it AND its predicted path (an arc from the robot's pose with the
  reference's curvature wr / vr, over Ri + Rk) enters the keep-out disc Rk = Ro + Rr + margin
  (margin = ``clear_margin``, default delta / 2, between Ro + Rr and Rc). A robot inside Ri that
  moves away from the obstacle, or passes it clear of Rk, is left to its tracking controller.
  Among the obstacles that capture, the nearest (least Dj) wins, and a nearer capturing obstacle
  takes over from the active one (Algorithm 2's hierarchy).
* Orbit direction per encounter, towards the reference: T = the reference extrapolated along its
  own arc by 2 Ri (a point of the reference path past the obstacle). If T lies to the left of the
  line robot -> obstacle the robot passes by the left (clockwise, s = +1), else by the right
  (s = -1): the orbit turns the robot toward the reference. When T is within 0.1 Rc of that line
  (the obstacle is right on the path) the side the robot's heading already points to wins (the
  smaller turn), then s = -1. Obstacles of kind 'robot' (active team-mates, which may be
  avoiding us at the same time) keep the thesis's fixed s = -1 (``robot_direction``): one common
  rotation sense makes two robots that avoid each other pass on the same hand (each keeps the
  other on its left) instead of both dodging to the same side. 'failed' robots stay on the floor
  and are treated as 'static' (thesis section 4: a failed robot is an obstacle for everyone).
* Release (instead of the sign test): the robot leaves the orbit as soon as (1) the reference
  point is outside Rk, (2) the reference's own path ahead (over Ri + Rk) does not enter Rk,
  (3) the straight segments robot -> reference and robot -> T' (T' = the reference extrapolated
  by Rc) clear Rk, and (4) the heading roughly points to T': within ``heading_tol_deg`` of the
  bearing, or the turn toward T' is away from the obstacle (a left turn on a clockwise orbit,
  which keeps the obstacle on the right, and conversely). For a reference path through the
  obstacle's centre the cycle crosses the path at right angles, so (4) must accept ~90 deg
  there, or the robot would loop once more. The tracking controller then pulls the robot
  straight to a reference that is not behind the obstacle. The robot also lets go when it leaves
  Ri + h. With no reference given (``ref=None``) Algorithm 1's sign test is used.
* Hysteresis: a released obstacle is disarmed until the robot leaves Ri + h (h = ``hysteresis``,
  default delta / 2). A disarmed obstacle recaptures only as a safety net, inside Rc, when the
  predicted path enters the bare collision disc Ro + Rr, or inside Rk while closing. This removes
  the chatter at Dj = Ri between Algorithms 1 and 2 (docs/thesis_model.md section 7).
* Speed: v_nominal is above the reference's speed (generic 0.25 m/s against 0.14 - 0.18 m/s)
  so an avoiding robot that fell behind loses no more ground. It is paced (``pace``, default
  on): while the robot is ahead of its reference along the reference's direction by lead [m],
  v = v_nominal clip(1 - lead / Rc, pace_min, 1), so a fast robot does not reach the far side
  long before a slow reference has crossed the obstacle and loop again (at the e-puck2 scale the
  reference needs ~17 s to cross, one loop takes ~25 s). The thesis's constant v is
  ``pace=False``; thd' is computed at the commanded v either way. The caller saturates (v, w)
  with the wheel limits (``RobotProfile.saturate``, which keeps the curvature).
* Beside a blocked reference (with ``pace``; obstacles of kinds 'static' and 'failed'): while
  the reference lies inside Rk and is not moving toward the obstacle's centre (a slot that
  a failed robot sweeps out of, or a still one), the robot goes along the cycle to the point
  nearest the reference and waits there: v = v_nominal clip(2 a, 0, 1), a [rad] the angle
  still to go in the orbit's direction (it slows over the last half radian, Rc / 2 of arc).
  When the reference is more than ``back_deg`` (45 deg) behind, the orbit's direction is
  reversed (the shorter way back). Without it the
  robot passed a slot that was about to clear and went round the obstacle once more: 12 s of
  the 24 s re-formation of e4_standby_six. A reference that crosses the obstacle (moving
  toward its centre) is met on the far side by the orbit as before.

Defaults per profile (``LimitCycleAvoider.for_profile``)
-------------------------------------------------------
k and v_nominal: the profile's gains k and v_avoid (``config/profiles.yaml``, with their
reasons: the thesis's k = 1.8 in simulations and 2.2 in experiments). The radii scale with the
robot radius Rr: delta = 2 Rr (generic 0.21 m, as the measured prototype's 0.2 m that kept every
pair >= 0.28 m apart; e-puck2 0.07 m), eps_c = delta / 4 (the cycle sits 0.75 delta outside
contact, the entry at Ri is eps_c outside the cycle), clear_margin = delta / 2 (Rk halfway
between contact and Ri), hysteresis = delta / 2. The field gain g = 1, pace_min = 0.2,
heading_tol_deg = 75.

Lengths [m], speeds [m/s], angles [rad] unless a name ends in ``_deg``; REP 103. No ROS import.
"""
import math
from dataclasses import dataclass
from typing import Iterable, Optional, Tuple

from .angles import wrap_angle
from .kinematics import integrate_unicycle

K_SIMULATION = 1.8          # orientation gain k of the thesis's simulations [1/s]
FORMS = ('normalised', 'printed')
KINDS = ('static', 'robot', 'failed')
MODES = ('tracking', 'avoiding')

# per-profile defaults, relative to the robot radius Rr (see the module docstring)
DELTA_PER_RADIUS = 2.0       # delta = 2 Rr
EPS_C_PER_DELTA = 0.25       # eps_c = delta / 4
CLEAR_PER_DELTA = 0.5        # keep-out margin = delta / 2
HYSTERESIS_PER_DELTA = 0.5   # h = delta / 2
HEADING_TOL_DEG = 75.0       # release: heading within this of the bearing to the reference [deg]
TIE_PER_RC = 0.1             # direction choice: |offset of T| below 0.1 Rc counts as a tie
PACE_MIN = 0.2               # pacing: the orbit speed never drops below 0.2 v_nominal
BACK_DEG = 45.0              # beside a blocked reference: reverse when it is this far behind
_TINY = 1e-12


@dataclass(frozen=True)
class Obstacle:
    """A disc to avoid.

    Attributes
    ----------
    name : str
        Unique name (also used for hysteresis bookkeeping and in the Decision).
    x, y : float
        Centre [m] in ``world``.
    radius : float
        Ro [m], >= 0.
    kind : str
        'static' (a fixed disc), 'robot' (an active team-mate; s = -1) or 'failed' (a failed
        robot, which stays where it stopped: treated as 'static').
    """
    name: str
    x: float
    y: float
    radius: float
    kind: str = 'static'

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError('Obstacle %r: kind must be one of %s, got %r'
                             % (self.name, KINDS, self.kind))
        if not (math.isfinite(self.x) and math.isfinite(self.y)):
            raise ValueError('Obstacle %r: centre must be finite' % (self.name,))
        if not (math.isfinite(self.radius) and self.radius >= 0.0):
            raise ValueError('Obstacle %r: radius must be finite and >= 0, got %r'
                             % (self.name, self.radius))


@dataclass(frozen=True)
class Cycle:
    """The active limit cycle, for rviz: centre (x, y) [m], radius rc [m], direction s
    (+1 clockwise, -1 counter-clockwise) and the region of influence ri [m]."""
    center: Tuple[float, float]
    rc: float
    s: int
    ri: float


@dataclass(frozen=True)
class Decision:
    """Outcome of one tick of :meth:`LimitCycleAvoider.step`.

    mode is 'tracking' (v, w, cycle and obstacle are None: run the tracking controller) or
    'avoiding' (v [m/s], w [rad/s] is the orbit command, before wheel saturation).
    """
    mode: str
    obstacle: Optional[str] = None
    v: Optional[float] = None
    w: Optional[float] = None
    cycle: Optional[Cycle] = None

    @property
    def cmd(self):
        """(v, w) when avoiding, else None."""
        return None if self.v is None else (self.v, self.w)


# ----------------------------------------------------------------------------- the field
def _radial(r2, rc, form, gain):
    """(q, dq/d(r^2)): radial factor of the field and its derivative with respect to r^2."""
    if form == 'printed':
        return gain * (rc * rc - r2), -gain
    if form == 'normalised':
        inv = 1.0 / (rc * rc)
        return gain * (1.0 - r2 * inv), -gain * inv
    raise ValueError('form must be one of %s, got %r' % (FORMS, form))


def limit_cycle_field(xs, ys, rc, s, form='normalised', gain=1.0):
    """Limit-cycle vector field (eq. 3.13 - 3.14) at (xs, ys) relative to the centre [m].

    Parameters
    ----------
    xs, ys : float
        Position relative to the cycle's centre [m].
    rc : float
        Cycle radius Rc [m], > 0.
    s : int
        +1 clockwise, -1 counter-clockwise.
    form : str
        'printed': s ys + g xs (Rc^2 - r^2) (eq. 3.13 - 3.14, g = 1 as printed);
        'normalised': s ys + g xs (1 - r^2 / Rc^2), scale-free (module docstring).
    gain : float
        Radial gain g (> 0).

    Returns
    -------
    (xs', ys') : (float, float)
        Only the direction matters to the orientation control.
    """
    q, _ = _radial(xs * xs + ys * ys, rc, form, gain)
    return s * ys + xs * q, -s * xs + ys * q


def limit_cycle_jacobian(xs, ys, rc, s, form='normalised', gain=1.0):
    """Jacobian ((dfx/dxs, dfx/dys), (dfy/dxs, dfy/dys)) of :func:`limit_cycle_field`."""
    q, dq = _radial(xs * xs + ys * ys, rc, form, gain)
    # d q / d xs = 2 xs dq, d q / d ys = 2 ys dq
    return ((q + 2.0 * dq * xs * xs, s + 2.0 * dq * xs * ys),
            (-s + 2.0 * dq * xs * ys, q + 2.0 * dq * ys * ys))


def desired_heading(xs, ys, th, v, rc, s, form='normalised', gain=1.0):
    """thd (eq. 3.15) and its analytic rate thd' along the unicycle motion.

    Parameters
    ----------
    xs, ys : float
        Robot position relative to the centre [m].
    th : float
        Robot heading [rad]; the robot moves with (x', y') = v (cos th, sin th) (eq. 3.2).
    v : float
        Robot linear velocity [m/s].
    rc, s, form, gain
        As :func:`limit_cycle_field`.

    Returns
    -------
    (thd [rad], thd' [rad/s])
        At the centre, where the field vanishes, (th, 0): keep going straight.
    """
    fx, fy = limit_cycle_field(xs, ys, rc, s, form, gain)
    n2 = fx * fx + fy * fy
    if n2 < _TINY:
        return th, 0.0
    (jxx, jxy), (jyx, jyy) = limit_cycle_jacobian(xs, ys, rc, s, form, gain)
    xd, yd = v * math.cos(th), v * math.sin(th)
    dfx = jxx * xd + jxy * yd
    dfy = jyx * xd + jyy * yd
    return math.atan2(fy, fx), (fx * dfy - fy * dfx) / n2


# ----------------------------------------------------------------------------- geometry
def _segment_distance(ax, ay, bx, by, ox, oy):
    """Distance [m] from (ox, oy) to the segment (ax, ay) - (bx, by)."""
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    u = 0.0 if L2 < _TINY else max(0.0, min(1.0, ((ox - ax) * dx + (oy - ay) * dy) / L2))
    return math.hypot(ax + u * dx - ox, ay + u * dy - oy)


def _arc_point(x, y, th, kappa, length):
    """Pose after ``length`` [m] along an arc of curvature kappa [1/m] from (x, y, th): the
    unicycle's exact arc (eq. 3.2) with v dt = length, w dt = kappa length."""
    return integrate_unicycle(x, y, th, length, kappa * length, 1.0)


def _arc_distance(x, y, th, kappa, length, ox, oy):
    """Least distance [m] from (ox, oy) to the arc of ``length`` [m], curvature kappa, from
    (x, y, th). Exact: on a circle the distance to a point is unimodal in the arc angle."""
    if abs(kappa * length) < 1e-6:
        x1, y1, _ = _arc_point(x, y, th, 0.0, length)
        return _segment_distance(x, y, x1, y1, ox, oy)
    rho = 1.0 / kappa                                    # signed turning radius
    cx, cy = x - rho * math.sin(th), y + rho * math.cos(th)
    dc = math.hypot(ox - cx, oy - cy)
    if abs(kappa) * length >= 2.0 * math.pi:
        return abs(dc - abs(rho))
    a0 = math.atan2(y - cy, x - cx)                      # polar angle of the start
    beta = math.atan2(oy - cy, ox - cx)                  # polar angle of the nearest point
    sweep = (beta - a0) % (2.0 * math.pi) if kappa > 0 else (a0 - beta) % (2.0 * math.pi)
    if sweep <= abs(kappa) * length:
        return abs(dc - abs(rho))
    x1, y1, _ = _arc_point(x, y, th, kappa, length)
    return min(math.hypot(x - ox, y - oy), math.hypot(x1 - ox, y1 - oy))


def _path_enters(x, y, th, kappa, length, ox, oy, radius):
    """True when a robot at (x, y) moving along th closes on (ox, oy) and its arc (curvature
    kappa, ``length``) comes within ``radius`` of it. Moving away never 'enters'."""
    if (ox - x) * math.cos(th) + (oy - y) * math.sin(th) <= 0.0:
        return False
    return _arc_distance(x, y, th, kappa, length, ox, oy) <= radius


def _ref_motion(ref):
    """(heading of motion [rad], path curvature [1/m], moving?) of a Reference."""
    if abs(ref.v) < 1e-9:
        return ref.theta, 0.0, False
    heading = ref.theta if ref.v > 0.0 else ref.theta + math.pi
    return heading, ref.w / ref.v, True


def _extrapolate(ref, length):
    """Point [m] ``length`` ahead along the reference's own arc (its position if stopped)."""
    heading, kappa, moving = _ref_motion(ref)
    if not moving:
        return ref.x, ref.y
    x, y, _ = _arc_point(ref.x, ref.y, heading, kappa, length)
    return x, y


def _sign(a):
    """Sign used by Algorithm 1's escape test; 0 counts as +1."""
    return 1 if a >= 0.0 else -1


# ----------------------------------------------------------------------------- avoider
class LimitCycleAvoider:
    """Limit-cycle avoidance with hierarchical action selection (Algorithms 1 - 2), one robot.

    Parameters
    ----------
    robot_radius : float
        Rr [m], >= 0.
    delta : float
        Safe margin delta [m] of eq. 3.18, > 0: Ri = Ro + Rr + delta.
    eps_c : float
        epsilon of eq. 3.19 [m], 0 < eps_c < delta: Rc = Ri - eps_c.
    k : float
        Orientation gain [1/s], > 0. Thesis: 1.8 (simulations), 2.2 (experiments).
    v_nominal : float
        Nominal forward speed while avoiding [m/s], > 0 (the thesis's constant v; the upper
        bound of the paced speed).
    hysteresis : float, optional
        h [m], >= 0: a released obstacle re-arms beyond Ri + h. Default delta / 2.
    form : str, optional
        Field form, 'normalised' or 'printed'. Default: 'printed' if ``literal`` else
        'normalised'.
    gain : float
        Radial gain g of the field (> 0).
    clear_margin : float, optional
        Keep-out margin [m]: Rk = Ro + Rr + clear_margin, 0 < clear_margin < delta - eps_c
        (so Rk < Rc). Default delta / 2 (clipped below delta - eps_c).
    heading_tol_deg : float
        Release when the heading is within this of the bearing to the reference [deg].
    robot_direction : int
        Orbit direction for obstacles of kind 'robot' (thesis: -1, counter-clockwise).
    pace : bool
        Slow down on the orbit while ahead of the reference (module docstring); False keeps
        the thesis's constant v_nominal.
    pace_min : float
        Lowest paced speed as a fraction of v_nominal, in (0, 1].
    back_deg : float
        Beside a blocked reference: reverse the orbit when the reference is more than this
        behind [deg], in (0, 180).
    literal : bool
        True: the printed algorithm (module docstring), the baseline.

    Raises
    ------
    ValueError
        On an invalid parameter, e.g. eps_c >= delta (eq. 3.19 requires eps_c < delta).
    """

    def __init__(self, robot_radius, delta, eps_c, k=K_SIMULATION, v_nominal=0.25,
                 hysteresis=None, form=None, gain=1.0, clear_margin=None,
                 heading_tol_deg=HEADING_TOL_DEG, robot_direction=-1, pace=True,
                 pace_min=PACE_MIN, back_deg=BACK_DEG, literal=False):
        def finite(name, val, lo=None, strict=True):
            if isinstance(val, bool) or not isinstance(val, (int, float)) \
                    or not math.isfinite(val):
                raise ValueError('LimitCycleAvoider: %s must be a finite number, got %r'
                                 % (name, val))
            if lo is not None and (val <= lo if strict else val < lo):
                raise ValueError('LimitCycleAvoider: %s must be %s %g, got %r'
                                 % (name, '>' if strict else '>=', lo, val))
            return float(val)

        self.robot_radius = finite('robot_radius', robot_radius, 0.0, strict=False)
        self.delta = finite('delta', delta, 0.0)
        self.eps_c = finite('eps_c', eps_c, 0.0)
        if not self.eps_c < self.delta:
            raise ValueError('LimitCycleAvoider: eq. 3.19 needs eps_c < delta, got eps_c = %g, '
                             'delta = %g' % (self.eps_c, self.delta))
        self.k = finite('k', k, 0.0)
        self.v_nominal = finite('v_nominal', v_nominal, 0.0)
        self.hysteresis = (HYSTERESIS_PER_DELTA * self.delta if hysteresis is None
                           else finite('hysteresis', hysteresis, 0.0, strict=False))
        self.literal = bool(literal)
        self.form = ('printed' if self.literal else 'normalised') if form is None else form
        if self.form not in FORMS:
            raise ValueError('LimitCycleAvoider: form must be one of %s, got %r'
                             % (FORMS, self.form))
        self.gain = finite('gain', gain, 0.0)
        room = self.delta - self.eps_c
        if clear_margin is None:
            clear_margin = min(CLEAR_PER_DELTA * self.delta, 0.9 * room)
        self.clear_margin = finite('clear_margin', clear_margin, 0.0)
        if not self.clear_margin < room:
            raise ValueError('LimitCycleAvoider: clear_margin must be < delta - eps_c = %g '
                             '(keep-out disc inside the cycle), got %g'
                             % (room, self.clear_margin))
        self.heading_tol = math.radians(finite('heading_tol_deg', heading_tol_deg, 0.0))
        if robot_direction not in (1, -1):
            raise ValueError('LimitCycleAvoider: robot_direction must be +1 or -1')
        self.robot_direction = int(robot_direction)
        self.pace = bool(pace)
        self.pace_min = finite('pace_min', pace_min, 0.0)
        if self.pace_min > 1.0:
            raise ValueError('LimitCycleAvoider: pace_min must be in (0, 1], got %g'
                             % self.pace_min)
        self.back = math.radians(finite('back_deg', back_deg, 0.0))
        if not self.back < math.pi:
            raise ValueError('LimitCycleAvoider: back_deg must be in (0, 180), got %g'
                             % back_deg)
        self.reset()

    @classmethod
    def for_profile(cls, profile, **overrides):
        """An avoider with the defaults for a ``profiles.RobotProfile`` (module docstring).

        delta = 2 Rr, eps_c = delta / 4, hysteresis = clear_margin = delta / 2; k and v_nominal
        the profile's gains k and v_avoid (``config/profiles.yaml``). Any constructor argument
        may be overridden.
        """
        delta = overrides.pop('delta', DELTA_PER_RADIUS * profile.radius)
        params = dict(k=profile.gains['k'], v_nominal=profile.gains['v_avoid'],
                      eps_c=EPS_C_PER_DELTA * delta, hysteresis=HYSTERESIS_PER_DELTA * delta)
        params.update(overrides)
        return cls(profile.radius, delta, **params)

    # -- radii of eq. 3.18 - 3.19 and the keep-out disc
    def region_radius(self, obstacle):
        """Ri = Ro + Rr + delta [m] (eq. 3.18)."""
        return obstacle.radius + self.robot_radius + self.delta

    def cycle_radius(self, obstacle):
        """Rc = Ri - eps_c [m] (eq. 3.19)."""
        return self.region_radius(obstacle) - self.eps_c

    def keep_out_radius(self, obstacle):
        """Rk = Ro + Rr + clear_margin [m]: what a path must not enter."""
        return obstacle.radius + self.robot_radius + self.clear_margin

    def reset(self):
        """Forget the active obstacle, the entry signs and the disarmed obstacles."""
        self.active = None          # name of the obstacle being avoided
        self.direction = None       # its s
        self._entry_signs = {}      # name -> (sgn xs, sgn ys) recorded on entry (Algorithm 1)
        self.disarmed = set()       # released obstacles waiting for Dj > Ri + h

    # -- control
    def orbit_command(self, pose, center, rc, s, v=None):
        """(v, w) of the orientation control on the cycle (centre, rc, s) (eq. 3.15 - 3.16).

        v = v_nominal unless given [m/s], w = thd' + k wrap(thd - th), with thd' analytic
        along the robot's motion at that v.
        """
        x, y, th = pose
        v = self.v_nominal if v is None else v
        thd, thd_dot = desired_heading(x - center[0], y - center[1], th, v, rc, s,
                                       self.form, self.gain)
        return v, thd_dot + self.k * wrap_angle(thd - th)

    def pace_speed(self, pose, ref, rc):
        """Orbit speed [m/s]: v_nominal, reduced while the robot is ahead of its reference.

        lead = (p - p_ref) . (cos thr, sin thr) [m] is how far the robot is ahead along the
        reference's direction; v = v_nominal clip(1 - lead / rc, pace_min, 1). A robot that
        is not ahead (lead <= 0) keeps the nominal speed; without a reference, or with
        ``pace=False`` or ``literal``, v = v_nominal (the thesis's constant speed).
        """
        if ref is None or not self.pace or self.literal:
            return self.v_nominal
        heading, _, moving = _ref_motion(ref)
        if not moving:
            return self.v_nominal
        lead = (pose[0] - ref.x) * math.cos(heading) + (pose[1] - ref.y) * math.sin(heading)
        return self.v_nominal * min(1.0, max(self.pace_min, 1.0 - lead / rc))

    def to_go(self, pose, obstacle, s, ref):
        """Beside a blocked reference (module docstring): the angle [rad] in (-pi, pi] the
        robot still has to go along the orbit of direction s to the point of the cycle nearest
        the reference (< 0: it is past it); None when the reference is not blocked: outside
        Rk, moving toward the obstacle's centre, or none; or the obstacle is a team-mate."""
        if ref is None or not self.pace or self.literal or obstacle.kind == 'robot':
            return None
        dx, dy = ref.x - obstacle.x, ref.y - obstacle.y
        if math.hypot(dx, dy) > self.keep_out_radius(obstacle):
            return None
        heading, _, moving = _ref_motion(ref)
        if moving and dx * math.cos(heading) + dy * math.sin(heading) < 0.0:
            return None
        # s = +1 (clockwise) orbits toward decreasing polar angle
        here = math.atan2(pose[1] - obstacle.y, pose[0] - obstacle.x)
        return wrap_angle(s * (here - math.atan2(dy, dx)))

    def _avoid(self, pose, obstacle, s, ref=None, to_go=None):
        rc = self.cycle_radius(obstacle)
        center = (obstacle.x, obstacle.y)
        v = self.pace_speed(pose, ref, rc)
        if to_go is not None:       # beside a blocked reference: stop at its nearest point
            v = min(v, self.v_nominal * min(1.0, max(0.0, 2.0 * to_go)))
        v, w = self.orbit_command(pose, center, rc, s, v)
        return Decision('avoiding', obstacle.name, v, w,
                        Cycle(center, rc, s, self.region_radius(obstacle)))

    def step(self, pose, obstacles: Iterable[Obstacle], ref=None):
        """One control tick: which controller runs, and the avoidance command.

        Parameters
        ----------
        pose : (float, float, float)
            Robot pose (x [m], y [m], theta [rad]).
        obstacles : iterable of Obstacle
            Everything to avoid this tick (not the robot itself), with unique names; their
            current positions (a moving team-mate re-centres its cycle every tick).
        ref : trajectories.Reference, optional
            The reference the tracking controller follows (used for the capture prediction,
            the orbit direction and the release). Ignored when ``literal``.

        Returns
        -------
        Decision
        """
        obstacles = list(obstacles)
        if self.literal:
            return self._step_literal(pose, obstacles)
        return self._step(pose, obstacles, ref)

    # -- the printed algorithm (baseline)
    def _step_literal(self, pose, obstacles):
        x, y, _ = pose
        best, best_d = None, math.inf
        for o in obstacles:
            d = math.hypot(x - o.x, y - o.y)
            if d > self.region_radius(o):
                self._entry_signs.pop(o.name, None)     # left the region: forget the entry
            if d < best_d:
                best, best_d = o, d
        self.active = self.direction = None
        if best is None or best_d > self.region_radius(best):
            return Decision('tracking')                  # Algorithm 2, line 4
        xs, ys = x - best.x, y - best.y
        now = (_sign(xs), _sign(ys))
        entry = self._entry_signs.setdefault(best.name, now)
        if now[0] != entry[0] and now[1] != entry[1]:
            return Decision('tracking')                  # Algorithm 1, line 4: escaped
        self.active, self.direction = best.name, -1
        return self._avoid(pose, best, -1)

    # -- the design
    def _step(self, pose, obstacles, ref):
        x, y, th = pose
        geo = {o.name: (o, math.hypot(x - o.x, y - o.y)) for o in obstacles}
        for name in list(self.disarmed):                 # hysteresis: re-arm beyond Ri + h
            if name not in geo or geo[name][1] > self.region_radius(geo[name][0]) \
                    + self.hysteresis:
                self.disarmed.discard(name)
        current = geo.get(self.active)
        if current is None:
            self.active = None
        else:
            o, d = current
            if d > self.region_radius(o) + self.hysteresis:
                self.active = None                       # pushed out of the region
            elif self._release_ok(pose, o, ref):
                self.active = None
                self.disarmed.add(o.name)
                self._entry_signs.pop(o.name, None)
        kappa = _ref_motion(ref)[1] if ref is not None else 0.0
        best, best_d = None, math.inf
        for name, (o, d) in geo.items():
            if name != self.active and d < best_d and self._captures(pose, o, d, kappa):
                best, best_d = o, d
        if best is not None and (self.active is None or best_d < geo[self.active][1]):
            self.active = best.name
            self.direction = self._choose_direction(pose, best, best_d, ref)
            self._entry_signs[best.name] = (_sign(x - best.x), _sign(y - best.y))
        if self.active is None:
            self.direction = None
            return Decision('tracking')
        o = geo[self.active][0]
        to_go = self.to_go(pose, o, self.direction, ref)
        if to_go is not None and to_go < -self.back:     # the shorter way back
            self.direction, to_go = -self.direction, -to_go
        return self._avoid(pose, o, self.direction, ref, to_go)

    def _captures(self, pose, o, d, kappa):
        """Capture rule (module docstring): the obstacle matters to the robot's motion."""
        x, y, th = pose
        contact = o.radius + self.robot_radius
        rk = self.keep_out_radius(o)
        closing = (o.x - x) * math.cos(th) + (o.y - y) * math.sin(th) > 0.0
        horizon = self.region_radius(o) + rk
        if o.name not in self.disarmed:
            if d > self.region_radius(o):
                return False
            return _path_enters(x, y, th, kappa, horizon, o.x, o.y, rk)
        # disarmed: only the safety net
        if d > self.cycle_radius(o):
            return False
        return (closing and d <= rk) or _path_enters(x, y, th, kappa, horizon, o.x, o.y,
                                                     contact)

    def _choose_direction(self, pose, o, d, ref):
        """Orbit direction s for a new encounter (module docstring)."""
        if o.kind == 'robot':
            return self.robot_direction
        x, y, th = pose
        ux, uy = (o.x - x) / max(d, _TINY), (o.y - y) / max(d, _TINY)
        if ref is not None:
            tx, ty = _extrapolate(ref, 2.0 * self.region_radius(o))
            offset = ux * (ty - y) - uy * (tx - x)       # > 0: T left of robot -> obstacle
            if abs(offset) > TIE_PER_RC * self.cycle_radius(o):
                return 1 if offset > 0.0 else -1
        side = ux * math.sin(th) - uy * math.cos(th)     # > 0: heading left of the obstacle
        return 1 if side > 0.0 else -1

    def _release_ok(self, pose, o, ref):
        """Leave the orbit? (module docstring: conditions 1 - 4, or Algorithm 1's sign test)."""
        x, y, th = pose
        if ref is None:
            entry = self._entry_signs.get(o.name)
            return entry is not None and _sign(x - o.x) != entry[0] \
                and _sign(y - o.y) != entry[1]
        rk = self.keep_out_radius(o)
        if math.hypot(ref.x - o.x, ref.y - o.y) <= rk:                       # (1)
            return False
        heading, kappa, moving = _ref_motion(ref)
        if moving and _path_enters(ref.x, ref.y, heading, kappa,
                                   self.region_radius(o) + rk, o.x, o.y, rk):  # (2)
            return False
        tx, ty = _extrapolate(ref, self.cycle_radius(o))
        if _segment_distance(x, y, ref.x, ref.y, o.x, o.y) <= rk \
                or _segment_distance(x, y, tx, ty, o.x, o.y) <= rk:          # (3)
            return False
        if math.hypot(tx - x, ty - y) > 1e-6:                                 # (4)
            aim = math.atan2(ty - y, tx - x)
        else:
            aim = heading
        turn = wrap_angle(aim - th)
        # s = +1 (clockwise) keeps the obstacle on the right: a left turn (turn > 0) leads
        # away from it, and conversely for s = -1
        return abs(turn) <= self.heading_tol or turn * self.direction > 0.0
