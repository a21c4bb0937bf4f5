"""The simulator's timetable (no ROS; wall times are passed in): outputs due at fixed periods of
simulated time, simulated time paced at ``speedup`` simulated seconds per wall second, and the
measured real-time factor.
"""

DUE_EPS = 1e-9   # [s] an output due at t is due at a step that lands on t despite rounding


class Periodic:
    """An output due at simulated times 0, period, 2 period, ...: asked at every physics step,
    ``due(t)`` is true at the first step at or after each instant, once per instant."""

    def __init__(self, period):
        self.period = float(period)
        self.next = 0.0

    def due(self, t):
        if t + DUE_EPS >= self.next:
            self.next += self.period
            return True
        return False


class Pacer:
    """Simulated time at ``speedup`` [sim s / wall s] (0: as fast as possible), measured from an
    anchor (wall time, simulated time) taken when time starts to run after a hold."""

    def __init__(self, speedup):
        self.speedup = float(speedup)
        self.anchor = None

    def hold(self):
        """Time is held (paused): pacing starts afresh when it runs again."""
        self.anchor = None

    def run(self, wall, t):
        """Time runs from simulated ``t`` at wall time ``wall`` (a no-op while anchored)."""
        if self.anchor is None:
            self.anchor = (wall, t)

    def delay(self, t, wall):
        """Wall seconds to sleep at wall time ``wall`` before publishing simulated time ``t``
        (0 when behind, unpaced or not anchored)."""
        if self.speedup <= 0 or self.anchor is None:
            return 0.0
        wall0, t0 = self.anchor
        return max(0.0, wall0 + (t - t0) / self.speedup - wall)


class RealTimeFactor:
    """Simulated seconds per wall second, measured over windows of at least ``window`` wall
    seconds from the first update."""

    def __init__(self, window=1.0):
        self.window = float(window)
        self.value = 0.0
        self._start = None

    def update(self, wall, t):
        """At wall time ``wall`` and simulated ``t``: True when a window closed and ``value``
        was renewed."""
        if self._start is None:
            self._start = (wall, t)
            return False
        wall0, t0 = self._start
        if wall - wall0 < self.window:
            return False
        self.value = (t - t0) / (wall - wall0)
        self._start = (wall, t)
        return True
