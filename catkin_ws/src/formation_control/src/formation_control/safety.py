"""Contact guard: a last resort under the limit cycles (not in the thesis).

The limit cycles (``limit_cycle``) keep a robot off an obstacle that holds still or moves slowly.
Two robots that both move towards each other (robots moving up a role in a tight formation, the
thesis's S3-5, whose adjacent slots are 0.31 m apart for 2 Rr = 0.21 m) can close faster than the
cycles react: measured 2 contacts and 0.184 m there. The guard bounds each robot's own closing
speed on every disc::

    v cos(beta) <= gain (gap - stop_gap),    gap = d - Ro - Rr,

beta = the obstacle's bearing from the robot's heading, d = centre distance. Turning is never
limited, so a braking robot still turns away, and motion along or away from the disc is free.
Each robot brakes on its own motion, so when two robots close on each other both brake and
their gap stops shrinking near ``stop_gap`` (less one control period's travel).
"""
import math

STOP_GAP = 0.02     # [m] gap at which closing motion stops
BRAKE_GAIN = 2.0    # [1/s] allowed closing speed per metre of gap beyond STOP_GAP


def guard(pose, v, obstacles, robot_radius, stop_gap=STOP_GAP, gain=BRAKE_GAIN):
    """Limit forward speed ``v`` [m/s] at ``pose`` (x, y, theta) so that the robot (radius
    ``robot_radius``) does not close on any of ``obstacles`` (``limit_cycle.Obstacle``) faster
    than the bound above. Returns (v, name of the obstacle that limited it, or '')."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    limited = ''
    for o in obstacles:
        dx, dy = o.x - x, o.y - y
        d = math.hypot(dx, dy)
        if d < 1e-9:
            continue
        cos_beta = (dx * c + dy * s) / d            # > 0: the obstacle is ahead
        closing = v * cos_beta                      # [m/s] own speed towards its centre
        if closing <= 0.0:
            continue
        allowed = max(0.0, gain * (d - o.radius - robot_radius - stop_gap))
        if closing > allowed:
            v, limited = allowed / cos_beta, o.name
    return v, limited
