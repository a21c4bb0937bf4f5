"""The simulator's physics, vectorised over robots (no ROS): the core of the ``/sim`` node.

One column per robot. Each physics step (fixed ``dt`` of simulated time):
  1. command selection: a robot whose last command is older than ``cmd_timeout`` gets (0, 0)
     (per-robot watchdog, the rule the e-puck2 driver enforces), a frozen robot gets (0, 0);
  2. wheels (eq. 3.2, ``kinematics``): rim speeds, saturation at the profile's hard clamp
     (both wheels scaled by one factor, keeping curvature), optional acceleration limit,
     optional noise a = f (u + b) with a bias b per robot and wheel and a random factor f per
     step (ARGoS's differential-steering model);
  3. exact arc integration (``kinematics.integrate_unicycle``);
  4. contact detection: robot-robot (distance < 2 Rr), robot-obstacle (< Ro + Rr) and arena
     bounds; each contact is reported once when it begins, and counted.
"""
import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import numpy as np

from formation_control.kinematics import integrate_unicycle, saturate_wheels


@dataclass
class WheelNoise:
    """ARGoS-style wheel noise: bias per robot and wheel [m/s], factor per step (mean 1)."""
    bias_std: float = 0.0
    factor_std: float = 0.0
    seed: int = 0


@dataclass
class ContactEvent:
    kind: str          # 'robot' | 'obstacle' | 'bounds'
    a: str
    b: str
    distance: float    # centre distance [m] ('bounds': how far outside [m])


@dataclass
class DiscObstacle:
    x: float
    y: float
    r: float
    name: str = ''


class World:
    """Robots of one profile on a plane with static disc obstacles.

    Parameters
    ----------
    names : robot names (column order).
    profile : ``profiles.RobotProfile``.
    poses : (N, 3) initial x [m], y [m], theta [rad].
    dt : physics step [s].
    cmd_timeout : watchdog [s]; None disables it (fault option).
    """

    def __init__(self, names: Sequence[str], profile, poses, dt=0.01, cmd_timeout=0.5,
                 obstacles: Sequence[DiscObstacle] = (), bounds: Optional[Tuple] = None,
                 noise: WheelNoise = WheelNoise(), accel_limit: Optional[float] = None):
        self.names = list(names)
        if len(set(self.names)) != len(self.names):
            raise ValueError('duplicate robot names: %s' % self.names)
        n = len(self.names)
        self.index = {name: i for i, name in enumerate(self.names)}
        self.profile = profile
        self.pose = np.array(poses, dtype=float).reshape(n, 3)
        if not np.all(np.isfinite(self.pose)):
            raise ValueError('initial poses must be finite')
        self.dt = float(dt)
        self.cmd_timeout = cmd_timeout
        self.obstacles = [DiscObstacle(o.x, o.y, o.r, o.name or 'obstacle%d' % k)
                          for k, o in enumerate(obstacles)]
        self.bounds = bounds            # (xmin, ymin, xmax, ymax) or None
        self.accel_limit = accel_limit if accel_limit is not None else profile.accel_limit
        self.t = 0.0
        self.steps = 0
        self.cmd = np.zeros((n, 2))              # last requested (v, w)
        self.cmd_time = np.full(n, -np.inf)      # when it arrived [s sim]
        self.wheels = np.zeros((n, 2))           # applied (right, left) rim speeds
        self.applied = np.zeros((n, 2))          # applied (v, w) of the last step
        self.frozen = np.zeros(n, dtype=bool)
        self._rng = np.random.default_rng(noise.seed)
        self._noise = noise
        self._bias = self._rng.normal(0.0, noise.bias_std, (n, 2)) if noise.bias_std else None
        self._contacts = set()
        self.counts = {'robot': 0, 'obstacle': 0, 'bounds': 0}
        self.min_robot_distance = math.inf    # [m] between centres, over every step so far
        self._obs = np.array([[o.x, o.y, o.r] for o in self.obstacles]).reshape(-1, 3)
        self._pairs = np.triu_indices(n, 1)      # robot pairs (i < j), tested every step

    # -- inputs -------------------------------------------------------------------------
    def set_command(self, name, v, w):
        """Store a command for robot ``name`` at the current time. Returns an error string
        (and stops the robot) for a non-finite command, None when accepted."""
        i = self.index[name]
        if not (math.isfinite(v) and math.isfinite(w)):
            self.cmd[i] = 0.0
            self.cmd_time[i] = self.t
            return 'refused non-finite command v=%r w=%r for %s: robot stopped' % (v, w, name)
        self.cmd[i] = (v, w)
        self.cmd_time[i] = self.t
        return None

    def set_frozen(self, name, frozen=True):
        self.frozen[self.index[name]] = frozen

    # -- physics ------------------------------------------------------------------------
    def commands_in_force(self):
        """(N, 2) commands the step will use, after the watchdog and freezing."""
        cmd = self.cmd.copy()
        if self.cmd_timeout is not None:
            stale = (self.t - self.cmd_time) > self.cmd_timeout
            cmd[stale] = 0.0
        cmd[self.frozen] = 0.0
        return cmd

    def step(self) -> List[ContactEvent]:
        """Advance one ``dt``; returns the contacts that began during the step."""
        p = self.profile
        cmd = self.commands_in_force()
        right, left = saturate_wheels(*p.wheels(cmd[:, 0], cmd[:, 1]), p.wheel_clamp)
        if self.accel_limit:
            dv = self.accel_limit * self.dt
            right = np.clip(right, self.wheels[:, 0] - dv, self.wheels[:, 0] + dv)
            left = np.clip(left, self.wheels[:, 1] - dv, self.wheels[:, 1] + dv)
        self.wheels[:, 0], self.wheels[:, 1] = right, left
        if self._bias is not None or self._noise.factor_std:
            moving = (np.abs(right) + np.abs(left)) > 0.0
            bias = self._bias if self._bias is not None else 0.0
            f = (self._rng.normal(1.0, self._noise.factor_std, (len(self.names), 2))
                 if self._noise.factor_std else 1.0)
            noisy = f * (np.stack([right, left], axis=1) + bias)
            right = np.where(moving, noisy[:, 0], right)
            left = np.where(moving, noisy[:, 1], left)
        v, w = p.unicycle(right, left)
        self.applied[:, 0], self.applied[:, 1] = v, w
        x, y, th = integrate_unicycle(self.pose[:, 0], self.pose[:, 1], self.pose[:, 2],
                                      v, w, self.dt)
        self.pose[:, 0], self.pose[:, 1], self.pose[:, 2] = x, y, th
        self.t = (self.steps + 1) * self.dt     # no accumulated rounding
        self.steps += 1
        return self._detect_contacts()

    def _detect_contacts(self):
        events = []
        now = set()
        xy = self.pose[:, :2]
        rr = self.profile.radius
        n = len(self.names)
        if n > 1:
            pi, pj = self._pairs
            d2 = (xy[pi, 0] - xy[pj, 0]) ** 2 + (xy[pi, 1] - xy[pj, 1]) ** 2
            self.min_robot_distance = min(self.min_robot_distance, math.sqrt(d2.min()))
            for k in np.flatnonzero(d2 < (2.0 * rr) ** 2):
                i, j = pi[k], pj[k]
                key = ('robot', self.names[i], self.names[j])
                now.add(key)
                if key not in self._contacts:
                    events.append(ContactEvent('robot', key[1], key[2], math.sqrt(d2[k])))
        if len(self._obs):
            d = np.sqrt(((xy[:, None, :] - self._obs[None, :, :2]) ** 2).sum(-1))
            ii, kk = np.nonzero(d < self._obs[None, :, 2] + rr)
            for i, k in zip(ii, kk):
                key = ('obstacle', self.names[i], self.obstacles[k].name)
                now.add(key)
                if key not in self._contacts:
                    events.append(ContactEvent('obstacle', key[1], key[2], float(d[i, k])))
        if self.bounds is not None:
            xmin, ymin, xmax, ymax = self.bounds
            out = np.maximum.reduce([xmin - xy[:, 0], xy[:, 0] - xmax,
                                     ymin - xy[:, 1], xy[:, 1] - ymax])
            for i in np.nonzero(out > 0.0)[0]:
                key = ('bounds', self.names[i], '')
                now.add(key)
                if key not in self._contacts:
                    events.append(ContactEvent('bounds', key[1], '', float(out[i])))
        for e in events:
            self.counts[e.kind] += 1
        self._contacts = now
        return events
