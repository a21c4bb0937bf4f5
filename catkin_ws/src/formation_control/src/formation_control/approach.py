"""Approach: a robot far from its desired posture drives forward to it at the profile's speed,
then hands over to the tracking controller (issue 14; not in the thesis).

Why: eq. 3.12's gains scale with the reference's speed (kx = kth = 2 eps sqrt(wr^2 + b vr^2),
ky = b vr), and so does the rate at which a lateral error closes (the robot corrects sideways
only by driving, at about vr). On the E4 circle (vr = 0.014 m/s) a follower 0.15 m from its new
slot converges with a time constant of about 10 s, while its wheels could cover the distance in
about 1.5 s; and with the slot behind it, v = vr cos(eth) + kx ex < 0 drives it backwards the
whole way (the demo's returning leader: 50 s in reverse).

The approach steers to the desired point p_d as it moves (velocity vd along thd):

    e = p_d - p,  d = |e|,   u = vd (cos thd, sin thd) + min(k d, v_c) e / d
    psi = atan2(u_y, u_x),   e_psi = wrap(psi - th)
    v = |u| max(cos e_psi, 0),   w = k_psi e_psi

so the robot turns towards the point and drives forward (never backwards: with the point behind
it turns on the spot first); u's feedback part closes the distance at v_c far away (a share of
the top speed: config/profiles.yaml ``approach_share``) and at the rate k near. The command is
blended with the tracking controller's by the distance:

    lam = clip((d - d_near) / (d_far - d_near), 0, 1),   cmd = lam approach + (1 - lam) tracking

so eq. 3.12 alone acts within d_near of the desired point (its behaviour near the slot, and the
thesis's gains, are unchanged) and the approach alone beyond d_far, with no switch between them
(a switch of controllers at one distance chattered in a prototype). d_far and d_near scale with
the formation (``distance``: config/profiles.yaml ``approach_distance``).
"""
import math
from dataclasses import dataclass

from .angles import wrap_angle

MODE = 'approaching'   # the controller state's mode while the approach has a share
NEAR_SHARE = 0.5       # d_near = NEAR_SHARE d_far
SPEED_SHARE = 0.8      # v_c's default share of the profile's top speed (room to turn)
HEADING_GAIN = 3.0     # k_psi [1/s]


@dataclass
class Approach:
    """The approach of a robot with top speed ``v_max`` [m/s] beyond ``distance`` [m] (d_far)
    of its desired point, closing at v_c = ``speed_share`` v_max far off (config/profiles.yaml
    ``approach_share``). ``gain`` k [1/s]: the rate the distance closes at near the point
    (default: v_c / d_far, so the speed reaches v_c at d_far)."""
    v_max: float
    distance: float
    gain: float = None
    heading_gain: float = HEADING_GAIN
    speed_share: float = SPEED_SHARE

    def __post_init__(self):
        for name in ('v_max', 'distance'):
            val = getattr(self, name)
            if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0.0):
                raise ValueError('Approach: %s must be a finite number > 0, got %r' % (name, val))
        if not (isinstance(self.speed_share, (int, float)) and 0.0 < self.speed_share <= 1.0):
            raise ValueError('Approach: speed_share (approach_share) must be a number in (0, 1], '
                             'a share of the top speed, got %r' % (self.speed_share,))
        self.speed = self.speed_share * self.v_max
        self.near = NEAR_SHARE * self.distance
        if self.gain is None:
            self.gain = self.speed / self.distance

    def share(self, pose, ref):
        """lam in [0, 1]: the approach's share of the command at ``pose`` for the desired
        posture ``ref`` (0 within d_near, 1 beyond d_far)."""
        d = math.hypot(ref.x - pose[0], ref.y - pose[1])
        return min(1.0, max(0.0, (d - self.near) / (self.distance - self.near)))

    def command(self, pose, ref):
        """The approach's (v [m/s], w [rad/s]) at ``pose`` (x, y, theta) to the moving desired
        posture ``ref`` (x, y, theta, v, w of trajectories.Reference)."""
        x, y, th = pose
        ex, ey = ref.x - x, ref.y - y
        d = math.hypot(ex, ey)
        ux, uy = ref.v * math.cos(ref.theta), ref.v * math.sin(ref.theta)
        if d > 1e-9:
            pull = min(self.gain * d, self.speed) / d
            ux, uy = ux + pull * ex, uy + pull * ey
        speed = math.hypot(ux, uy)
        if speed < 1e-9:
            return 0.0, 0.0
        e_psi = wrap_angle(math.atan2(uy, ux) - th)
        return speed * max(math.cos(e_psi), 0.0), self.heading_gain * e_psi

    def blend(self, pose, ref, tracking_cmd):
        """(v, w, lam): the command for ``pose`` given the tracking controller's
        ``tracking_cmd`` (v, w) for the same ``ref``."""
        lam = self.share(pose, ref)
        if lam <= 0.0:
            return tracking_cmd[0], tracking_cmd[1], 0.0
        v, w = self.command(pose, ref)
        return (lam * v + (1.0 - lam) * tracking_cmd[0],
                lam * w + (1.0 - lam) * tracking_cmd[1], lam)
