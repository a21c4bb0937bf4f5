"""The simulator's pose sensor in ``localization: ideal``: an imitation of the overhead camera
(no ROS).

Every sample (``sample(t, poses)``, at the pose rate) measures each robot's true pose and adds
gaussian noise: x and y with standard deviation ``noise_xy`` [m] each, theta with
``noise_theta`` [rad]. A robot's sample is lost with probability ``dropout``, and while its
localization is dropped (the drop_localization fault: until a time, or until restored). The
measurements come out ``latency`` [s] of simulated time later (``release(t)``), stamped with
the time they were taken, in the order they were taken.

Randomness comes from one numpy generator seeded with the run's seed + 1 (the wheel noise of
``world.World`` draws from the seed itself), drawn in a fixed order per sample (x, y noise when
``noise_xy``, theta noise when ``noise_theta``, dropout when ``dropout``): a run with the same
seed and options sees the same measurements.
"""
import collections
import math

import numpy as np

RELEASE_EPS = 1e-9   # [s] a measurement due at t is released by release(t) despite rounding

PoseSample = collections.namedtuple('PoseSample', 'stamp index robot x y theta')
PoseSample.__doc__ = ('A measured pose: taken at simulated time stamp [s], of robot number '
                      'index (name robot), x, y [m], theta [rad, not wrapped].')


class PoseSensor:
    """Noisy, delayed, lossy pose measurements of robots ``names`` (column order of poses)."""

    def __init__(self, names, noise_xy=0.0, noise_theta=0.0, latency=0.0, dropout=0.0, seed=0):
        self.names = list(names)
        self.noise_xy = float(noise_xy)
        self.noise_theta = float(noise_theta)
        self.latency = float(latency)
        self.dropout = float(dropout)
        self.rng = np.random.default_rng(int(seed) + 1)
        self.dropped_until = {n: -math.inf for n in self.names}   # inf: until restored
        self._pending = collections.deque()   # (release time, PoseSample), in release order

    def drop(self, robot, t, duration=0.0):
        """The drop_localization fault from time ``t``: no measurement of ``robot`` for
        ``duration`` [s], or until ``restore`` when duration <= 0. Returns the end time."""
        until = t + duration if duration > 0 else math.inf
        self.dropped_until[robot] = until
        return until

    def restore(self, robot):
        """End the drop_localization fault of ``robot``: its next sample is measured again."""
        self.dropped_until[robot] = -math.inf

    def sample(self, t, poses):
        """Measure the (N, 3) true ``poses`` [x, y, theta] at simulated time ``t``; the
        measurements are released by ``release(t + latency)``."""
        n = len(self.names)
        noise = np.zeros((n, 3))
        if self.noise_xy:
            noise[:, :2] = self.rng.normal(0.0, self.noise_xy, (n, 2))
        if self.noise_theta:
            noise[:, 2] = self.rng.normal(0.0, self.noise_theta, n)
        lost = self.rng.random(n) < self.dropout if self.dropout else np.zeros(n, bool)
        measured = np.asarray(poses, dtype=float).reshape(n, 3) + noise
        for i, name in enumerate(self.names):
            if lost[i] or t < self.dropped_until[name]:
                continue
            x, y, th = measured[i]
            self._pending.append((t + self.latency,
                                  PoseSample(t, i, name, float(x), float(y), float(th))))

    def release(self, t):
        """The measurements due by simulated time ``t`` (taken at or before t - latency), oldest
        first; each is released once."""
        out = []
        while self._pending and self._pending[0][0] <= t + RELEASE_EPS:
            out.append(self._pending.popleft()[1])
        return out

    @property
    def pending(self):
        """How many measurements are taken but not released yet."""
        return len(self._pending)
