"""Reference trajectories for the leader (thesis section 3.4, eq. 3.20 - 3.21).

Each trajectory is a small immutable object with ``position(t)`` and ``sample(t)``; ``sample``
returns a :class:`Reference` (pose, v, w and their time derivatives), all computed analytically
from the parametrisation (no finite differences), for the tracking controller of eq. 3.12.

* :class:`Circle` -- eq. 3.20: [xr, yr] = [xc, yc] + r [cos(alpha t), sin(alpha t)],
  alpha = 2 pi / T. Counter-clockwise from angle 0, i.e. from (xc + r, yc) heading +90 deg at
  t = 0, as the thesis prints it (consistent with S4: leader at (4, 0) heading 90 deg at t = 0
  and near (-3.8, 1.6) at t = 259 s with T = 180 s). ``clockwise`` flips the sign of alpha and
  ``phase`` [rad] shifts the start angle.
* :class:`Line` -- eq. 3.21: [xr, yr] = [xi, yi] + [alpha t, alpha t], alpha = 4.14 pi / T, a
  line of gradient 1. Generalised to any heading: p(t) = start + speed t [cos h, sin h], so the
  thesis's alpha is the per-axis rate speed cos(45 deg); S3-2 (T = 100 s) has alpha = 0.130 m/s
  per axis and speed = alpha sqrt(2) = 0.184 m/s along the line.
* :class:`Lemniscate` -- lemniscate of Bernoulli of half-width a (not in the thesis), with
  s = 2 pi t / T: x = xc + a cos s / (1 + sin^2 s), y = yc + a sin s cos s / (1 + sin^2 s).
  Its path speed is (2 pi a / T) / sqrt(1 + sin^2 s) > 0 everywhere; it starts at (xc + a, yc)
  heading +90 deg, runs the right lobe counter-clockwise and the left lobe clockwise.

From the path derivatives the unicycle reference follows (as eq. 3.8 - 3.11 for the followers):
theta = atan2(y', x'), v = sqrt(x'^2 + y'^2), w = (x' y'' - y' x'') / v^2 (the curvature formula
with "-", see docs/thesis_model.md section 3), v_dot = (x' x'' + y' y'') / v and
w_dot = ((x' y''' - y' x''') v^2 - (x' y'' - y' x'') 2 (x' x'' + y' y'')) / v^4.

Angles [rad] unless a name ends in ``_deg``; lengths [m]; times [s]; REP 103 (z up, CCW > 0).
"""
import math
from dataclasses import dataclass

from .angles import wrap_angle


@dataclass(frozen=True)
class Reference:
    """A reference posture and its rates (SI units, REP 103: x forward, z up, angles CCW).

    Attributes
    ----------
    x, y : float
        Position [m] in ``world``.
    theta : float
        Heading [rad], wrapped to (-pi, pi].
    v, w : float
        Linear [m/s] and angular [rad/s] reference velocities.
    v_dot, w_dot : float
        Their time derivatives [m/s^2], [rad/s^2].
    """
    x: float
    y: float
    theta: float
    v: float = 0.0
    w: float = 0.0
    v_dot: float = 0.0
    w_dot: float = 0.0

    @property
    def pose(self):
        """(x [m], y [m], theta [rad])."""
        return (self.x, self.y, self.theta)


def reference_from_derivatives(x, y, d1, d2, d3, reverse=False):
    """Unicycle reference from a planar path and its first three time derivatives.

    Parameters
    ----------
    x, y : float
        Position [m].
    d1, d2, d3 : (float, float)
        (x', y') [m/s], (x'', y'') [m/s^2], (x''', y''') [m/s^3].
    reverse : bool
        Drive the path backwards (eq. 3.8 with k = 1, eq. 3.10 with the minus sign):
        theta += pi, v and v_dot change sign; w and w_dot are unchanged.

    Returns
    -------
    Reference

    Notes
    -----
    The caller guards the degenerate case x'^2 + y'^2 ~ 0 (heading undefined).
    """
    (x1, y1), (x2, y2), (x3, y3) = d1, d2, d3
    d = x1 * x1 + y1 * y1                     # v^2 [m^2/s^2]
    v = math.sqrt(d)
    n = x1 * y2 - y1 * x2                     # eq. 3.11, corrected sign (minus)
    dd = 2.0 * (x1 * x2 + y1 * y2)            # d(v^2)/dt
    dn = x1 * y3 - y1 * x3                    # dn/dt (the x'' y'' terms cancel)
    w = n / d
    w_dot = (dn * d - n * dd) / (d * d)
    v_dot = 0.5 * dd / v
    theta = math.atan2(y1, x1)
    if reverse:
        theta, v, v_dot = theta + math.pi, -v, -v_dot
    return Reference(x, y, wrap_angle(theta), v, w, v_dot, w_dot)


def _point(p, name):
    """A 2-vector of finite floats, or ValueError naming the parameter."""
    try:
        px, py = (float(c) for c in p)
    except (TypeError, ValueError):
        raise ValueError('%s must be a pair [x, y] of numbers, got %r' % (name, p)) from None
    if not (math.isfinite(px) and math.isfinite(py)):
        raise ValueError('%s must be finite, got %r' % (name, p))
    return px, py


def _number(val, name, positive=False, nonnegative=False):
    """A finite float, optionally > 0 or >= 0, or ValueError naming the parameter."""
    if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val):
        raise ValueError('%s must be a finite number, got %r' % (name, val))
    if positive and not val > 0.0:
        raise ValueError('%s must be > 0, got %r' % (name, val))
    if nonnegative and not val >= 0.0:
        raise ValueError('%s must be >= 0, got %r' % (name, val))
    return float(val)


class Circle:
    """Circle of eq. 3.20, traversed once per period.

    Parameters
    ----------
    center : (float, float)
        (xc, yc) [m].
    radius : float
        r [m], > 0.
    period : float
        T [s], > 0: one lap per period.
    clockwise : bool
        False (default, the thesis's): counter-clockwise.
    phase : float
        Start angle [rad] on the circle; 0 starts at (xc + r, yc).
    """

    def __init__(self, center, radius, period, clockwise=False, phase=0.0):
        self.center = _point(center, 'center')
        self.radius = _number(radius, 'radius', positive=True)
        self.period = _number(period, 'period', positive=True)
        self.clockwise = bool(clockwise)
        self.phase = _number(phase, 'phase')
        # signed angular rate alpha [rad/s] (eq. 3.20), negative for clockwise
        self.alpha = (-1.0 if self.clockwise else 1.0) * 2.0 * math.pi / self.period

    def _angle(self, t):
        return self.alpha * t + self.phase

    def position(self, t):
        """(x [m], y [m]) at time t [s] (eq. 3.20)."""
        s = self._angle(t)
        return (self.center[0] + self.radius * math.cos(s),
                self.center[1] + self.radius * math.sin(s))

    def sample(self, t):
        """:class:`Reference` at time t [s]: constant v = r |alpha|, w = alpha."""
        s = self._angle(t)
        x, y = self.position(t)
        # tangent direction: angle + 90 deg (CCW) or - 90 deg (CW)
        theta = s + math.copysign(0.5 * math.pi, self.alpha)
        return Reference(x, y, wrap_angle(theta), self.radius * abs(self.alpha), self.alpha,
                         0.0, 0.0)

    def __repr__(self):
        return ('Circle(center=%r, radius=%g, period=%g, clockwise=%r, phase=%g)'
                % (self.center, self.radius, self.period, self.clockwise, self.phase))


class Line:
    """Straight line of eq. 3.21, generalised to any heading.

    Parameters
    ----------
    start : (float, float)
        (xi, yi) [m], the position at t = 0.
    heading_deg : float
        Direction of travel [deg]; 45 gives the thesis's x = y = 1 + alpha t from (1, 1).
    speed : float
        Speed along the line [m/s], >= 0 (0 is a stopped reference).
        Eq. 3.21's per-axis rate is alpha = speed cos(45 deg).
    """

    def __init__(self, start, heading_deg, speed):
        self.start = _point(start, 'start')
        self.heading_deg = _number(heading_deg, 'heading_deg')
        self.speed = _number(speed, 'speed', nonnegative=True)
        self.heading = wrap_angle(math.radians(self.heading_deg))   # [rad]
        self._dir = (math.cos(self.heading), math.sin(self.heading))

    def position(self, t):
        """(x [m], y [m]) at time t [s] (eq. 3.21)."""
        return (self.start[0] + self.speed * t * self._dir[0],
                self.start[1] + self.speed * t * self._dir[1])

    def sample(self, t):
        """:class:`Reference` at time t [s]: heading fixed, v = speed, w = 0."""
        x, y = self.position(t)
        return Reference(x, y, self.heading, self.speed, 0.0, 0.0, 0.0)

    def __repr__(self):
        return ('Line(start=%r, heading_deg=%g, speed=%g)'
                % (self.start, self.heading_deg, self.speed))


# --- order-3 Taylor jets: [f, f', f'', f'''] with exact Leibniz rules (no finite differences)
_BINOM = ((1,), (1, 1), (1, 2, 1), (1, 3, 3, 1))


def _jmul(f, g):
    """Derivatives 0..3 of f g (Leibniz rule)."""
    return [sum(_BINOM[n][k] * f[k] * g[n - k] for k in range(n + 1)) for n in range(4)]


def _jdiv(f, g):
    """Derivatives 0..3 of h = f / g, from f = h g (Leibniz rule solved for h^(n))."""
    h = []
    for n in range(4):
        acc = f[n] - sum(_BINOM[n][k] * g[k] * h[n - k] for k in range(1, n + 1))
        h.append(acc / g[0])
    return h


class Lemniscate:
    """Lemniscate of Bernoulli of half-width a, traversed once per period.

    x = xc + a cos s / (1 + sin^2 s),  y = yc + a sin s cos s / (1 + sin^2 s),  s = 2 pi t / T.

    Parameters
    ----------
    center : (float, float)
        (xc, yc) [m], the crossing point.
    a : float
        Half-width [m], > 0 (x spans [xc - a, xc + a], y spans +-a / (2 sqrt 2)).
    period : float
        T [s], > 0.

    Notes
    -----
    Path speed v = (2 pi a / T) / sqrt(1 + sin^2 s), between 2 pi a / (sqrt(2) T) at the
    crossing and 2 pi a / T at the tips: smooth and > 0 everywhere.
    """

    def __init__(self, center, a, period):
        self.center = _point(center, 'center')
        self.a = _number(a, 'a', positive=True)
        self.period = _number(period, 'period', positive=True)
        self.alpha = 2.0 * math.pi / self.period     # ds/dt [rad/s]

    def _jets(self, t):
        """Jets of x(t) and y(t) (derivatives 0..3) relative to the centre."""
        al, s = self.alpha, self.alpha * t
        sn, cs = math.sin(s), math.cos(s)
        sin_j = [sn, al * cs, -al * al * sn, -al ** 3 * cs]
        cos_j = [cs, -al * sn, -al * al * cs, al ** 3 * sn]
        den = _jmul(sin_j, sin_j)
        den[0] += 1.0
        xj = _jdiv([self.a * c for c in cos_j], den)
        yj = _jdiv([self.a * c for c in _jmul(sin_j, cos_j)], den)
        return xj, yj

    def position(self, t):
        """(x [m], y [m]) at time t [s]."""
        s = self.alpha * t
        sn, cs = math.sin(s), math.cos(s)
        k = self.a / (1.0 + sn * sn)
        return self.center[0] + k * cs, self.center[1] + k * sn * cs

    def sample(self, t):
        """:class:`Reference` at time t [s], from the exact path derivatives."""
        xj, yj = self._jets(t)
        return reference_from_derivatives(self.center[0] + xj[0], self.center[1] + yj[0],
                                          (xj[1], yj[1]), (xj[2], yj[2]), (xj[3], yj[3]))

    def __repr__(self):
        return 'Lemniscate(center=%r, a=%g, period=%g)' % (self.center, self.a, self.period)


# spec type -> (class, required keys, optional keys)
_SPECS = {
    'circle': (Circle, ('center', 'radius', 'period'), ('clockwise', 'phase_deg')),
    'line': (Line, ('start', 'heading_deg', 'speed'), ()),
    'lemniscate': (Lemniscate, ('center', 'a', 'period'), ()),
}


def make_trajectory(spec):
    """Build a trajectory from the scenario dict form (docs/INTERFACE.md, "Scenarios").

    Parameters
    ----------
    spec : dict
        ``{type: circle, center: [xc, yc], radius: r, period: T}`` (optional ``clockwise``
        (bool, default false), ``phase_deg`` (start angle [deg], default 0));
        ``{type: line, start: [xi, yi], heading_deg: h, speed: s}``;
        ``{type: lemniscate, center: [xc, yc], a: a, period: T}``.

    Returns
    -------
    Circle | Line | Lemniscate

    Raises
    ------
    ValueError
        Unknown ``type``, unknown or missing keys (the message names the key and the allowed
        keys), or an invalid value.
    """
    if not isinstance(spec, dict):
        raise ValueError('trajectory must be a mapping with a "type" key, got %r' % (spec,))
    if 'type' not in spec:
        raise ValueError('trajectory: missing key "type"; allowed types: %s' % sorted(_SPECS))
    kind = spec['type']
    if kind not in _SPECS:
        raise ValueError('trajectory: unknown type %r; allowed types: %s'
                         % (kind, sorted(_SPECS)))
    cls, required, optional = _SPECS[kind]
    allowed = ('type',) + required + optional
    params = {k: v for k, v in spec.items() if k != 'type'}
    for key in params:
        if key not in allowed:
            raise ValueError('trajectory (%s): unknown key %r; allowed keys: %s'
                             % (kind, key, list(allowed)))
    for key in required:
        if key not in params:
            raise ValueError('trajectory (%s): missing key %r; required keys: %s, optional: %s'
                             % (kind, key, list(required), list(optional)))
    if kind == 'circle':
        cw = params.pop('clockwise', False)
        if not isinstance(cw, bool):
            raise ValueError('trajectory (circle): key "clockwise" must be true or false, got %r'
                             % (cw,))
        phase = math.radians(_number(params.pop('phase_deg', 0.0), 'phase_deg'))
        return Circle(clockwise=cw, phase=phase, **params)
    return cls(**params)
