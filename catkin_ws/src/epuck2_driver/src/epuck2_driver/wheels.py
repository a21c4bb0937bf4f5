"""Unicycle commands to e-puck2 wheel steps and back, and odometry from the step counters
(no ROS).

The physically correct conversion (reference section 3.1): a wheel of radius r turning at s
steps/s with N steps per revolution moves its rim at s * 2 pi r / N m/s, and a differential
drive of axle L has v = (vR + vL) / 2, w = (vR - vL) / L (thesis eq. 3.2). GCtronic's driver
instead computes trunc(83.333 v -+ 220.833 w) (mixed cm and m): about 95 times too slow in
linear speed and 5 % too fast in turning. Commands beyond the firmware's clamp (MOTOR_SPEED_LIMIT,
1100 steps/s, reference section 2) are scaled down on both wheels by one factor, which keeps the
path's curvature w / v, instead of being clipped per wheel by the firmware.
"""
import math
from dataclasses import dataclass

STEPS_PER_REV = 1000          # 20-step motor, 50:1 gear (reference section 2)
FIRMWARE_CLAMP = 1100         # [steps/s] MOTOR_SPEED_LIMIT, F407 motors.h
COUNTER_MODULO = 1 << 16      # the step counters are sent as int16 (reference section 1.5)


@dataclass(frozen=True)
class WheelGeometry:
    """Wheel radius and axle [m], steps per wheel revolution, the speed clamp [steps/s]."""
    wheel_radius: float
    axle: float
    steps_per_rev: int = STEPS_PER_REV
    clamp: int = FIRMWARE_CLAMP

    def __post_init__(self):
        for name in ('wheel_radius', 'axle', 'steps_per_rev', 'clamp'):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError('wheel geometry: %s = %r must be a finite number > 0'
                                 % (name, value))

    @property
    def metres_per_step(self):
        return 2.0 * math.pi * self.wheel_radius / self.steps_per_rev

    def wheel_speeds(self, v, w):
        """(left, right) wheel speeds [steps/s], not rounded, for v [m/s], w [rad/s], scaled
        together so that neither exceeds the clamp. ValueError for a non-finite input."""
        if not (math.isfinite(v) and math.isfinite(w)):
            raise ValueError('non-finite command v=%r w=%r' % (v, w))
        left = (v - 0.5 * w * self.axle) / self.metres_per_step
        right = (v + 0.5 * w * self.axle) / self.metres_per_step
        peak = max(abs(left), abs(right))
        if not math.isfinite(peak):
            raise ValueError('command v=%r w=%r out of range' % (v, w))
        if peak > self.clamp:
            left, right = left * self.clamp / peak, right * self.clamp / peak
        return left, right

    def steps_from_twist(self, v, w):
        """``wheel_speeds`` rounded to the firmware's integer steps/s."""
        left, right = self.wheel_speeds(v, w)
        return int(round(left)), int(round(right))

    def twist_from_steps(self, left, right):
        """(v [m/s], w [rad/s]) of wheel speeds [steps/s] (eq. 3.2)."""
        vl, vr = left * self.metres_per_step, right * self.metres_per_step
        return 0.5 * (vr + vl), (vr - vl) / self.axle


class Dither:
    """Integer wheel speeds whose average over successive commands is the exact one: each
    command's rounding error is carried into the next (error diffusion). The firmware takes
    whole steps/s, 1.3e-4 m/s apart: at the thesis's lab speed (0.014 m/s, about 108 steps/s)
    plain rounding is a 0.5 % speed error, which the tracking law's small gains leave as a few
    mm of formation error; carried, the average speed is exact."""

    def __init__(self, clamp=FIRMWARE_CLAMP):
        self.clamp = clamp
        self.carry = [0.0, 0.0]

    def __call__(self, left, right):
        out = []
        for i, s in enumerate((left, right)):
            target = s + self.carry[i]
            q = max(-self.clamp, min(self.clamp, int(round(target))))
            self.carry[i] = target - q if q != 0 or s != 0 else 0.0
            out.append(q)
        return tuple(out)

    def reset(self):
        self.carry = [0.0, 0.0]


def counter_delta(new, old):
    """Steps between two int16 counter readings, across the wrap at +-32768 (the shorter way:
    right for any motion of less than 32768 steps, about 4 m, between two readings)."""
    return (new - old + COUNTER_MODULO // 2) % COUNTER_MODULO - COUNTER_MODULO // 2


class Odometry:
    """Planar pose from the step counters: the midpoint rule on each interval's step deltas, as
    GCtronic's driver (DRV 840-917), with the wrap handled. Times [s] are the readings'."""

    def __init__(self, geometry, x=0.0, y=0.0, theta=0.0):
        self.geometry = geometry
        self.x, self.y, self.theta = x, y, theta
        self.v = self.w = 0.0
        self._last = None           # (t, left, right) of the previous reading

    def update(self, t, left, right):
        """A reading of the counters at time ``t``; returns (x, y, theta, v, w)."""
        if self._last is None:
            self._last = (t, left, right)
            return self.x, self.y, self.theta, self.v, self.w
        t0, l0, r0 = self._last
        self._last = (t, left, right)
        g = self.geometry
        dl = counter_delta(left, l0) * g.metres_per_step
        dr = counter_delta(right, r0) * g.metres_per_step
        ds, dth = 0.5 * (dl + dr), (dr - dl) / g.axle
        mid = self.theta + 0.5 * dth
        self.x += ds * math.cos(mid)
        self.y += ds * math.sin(mid)
        self.theta = math.atan2(math.sin(self.theta + dth), math.cos(self.theta + dth))
        dt = t - t0
        if dt > 0:
            self.v, self.w = ds / dt, dth / dt
        return self.x, self.y, self.theta, self.v, self.w
