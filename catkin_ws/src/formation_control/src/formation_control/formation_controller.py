"""One robot's formation controller: role -> desired posture -> avoidance or tracking -> wheels.

Per tick (a new pose at time t):
* role 0 (leader): the desired posture is the global, time-parametrised reference
  ``trajectory.sample(t)`` (thesis section 3.3). A robot that takes over the lead keeps this
  reference: it drives to where the reference is now (it may be behind it), and the avoidance
  keeps it off the failed leader, which stays on the floor as an obstacle.
* role k >= 1 (follower): the desired posture of slot k (eq. 3.6 - 3.11, ``posture``) built
  from the leader's filtered state (``/team/leader_state``), extrapolated to t along the
  leader's arc so that message latency does not bend the generated trajectory.
* no role, no leader state, or a stopped reference: hold still (zero command): the tracking
  law needs persistent excitation (thesis_model.md section 2).
Then the limit-cycle avoider (Algorithm 2) decides between its orbit command and the tracking
controller (eq. 3.12); the command is saturated at the profile's wheel limit keeping curvature,
and the contact guard (``safety``, not in the thesis) bounds the speed of closing on any disc.
"""
from dataclasses import dataclass
from typing import Optional

from formation_control.kinematics import integrate_unicycle
from formation_control.limit_cycle import LimitCycleAvoider
from formation_control.posture import LeaderState, LeaderStateFilter, desired_posture
from formation_control.safety import BRAKE_GAIN, STOP_GAP, guard
from formation_control.tracking import TrackingController, tracking_errors

LEADER_STATE_TIMEOUT = 1.0   # [s] a follower waits when the leader's state is older


@dataclass
class Output:
    v: float
    w: float
    mode: str                 # tracking | avoiding | waiting | holding
    ref: Optional[object] = None      # trajectories.Reference (desired posture)
    errors: tuple = (0.0, 0.0, 0.0)
    obstacle: str = ''
    cycle: Optional[object] = None    # limit_cycle.Cycle
    braking: str = ''                 # the disc the contact guard braked for


class FormationController:
    """Binds one robot's gains, profile, trajectory and slots; ``step`` is pure per tick.

    Parameters
    ----------
    profile : profiles.RobotProfile
    trajectory : object with ``sample(t) -> Reference`` (``trajectories``)
    slots : list of scenario.Slot, role order (role 1 first)
    gains : dict of a scenario's ``controller:`` keys (eps, b, k, v_avoid, delta, eps_c,
        hysteresis, literal_avoidance, stop_gap, brake_gain; README "Scenario files"); eps, b,
        k and v_avoid default to the profile's ``gains`` (config/profiles.yaml)
    """

    def __init__(self, profile, trajectory, slots, gains=None):
        g = dict(profile.gains)
        g.update(gains or {})
        self.profile = profile
        self.trajectory = trajectory
        self.slots = list(slots)
        self.tracker = TrackingController(eps=g['eps'], b=g['b'])
        over = {'k': g['k']}
        for key, arg in (('delta', 'delta'), ('eps_c', 'eps_c'), ('hysteresis', 'hysteresis'),
                         ('v_avoid', 'v_nominal'), ('literal_avoidance', 'literal')):
            if key in g:
                over[arg] = g[key]
        if 'delta' in over and 'eps_c' not in over:
            over['eps_c'] = 0.25 * over['delta']
        self.avoider = LimitCycleAvoider.for_profile(profile, **over)
        self.filter = LeaderStateFilter()
        self.stop_gap = float(g.get('stop_gap', STOP_GAP))
        self.brake_gain = float(g.get('brake_gain', BRAKE_GAIN))

    def desired(self, t, role, leader: Optional[LeaderState], leader_t=None):
        """The desired posture (a Reference) for ``role`` at t, or None to wait."""
        if role == 0:
            return self.trajectory.sample(t)
        if role < 1 or role > len(self.slots) or leader is None:
            return None
        dt = 0.0 if leader_t is None else t - leader_t
        if dt < -LEADER_STATE_TIMEOUT or dt > LEADER_STATE_TIMEOUT:
            return None
        if dt:
            x, y, th = integrate_unicycle(leader.x, leader.y, leader.theta, leader.v, leader.w,
                                          dt)
            leader = LeaderState(x, y, th, leader.v + leader.v_dot * dt,
                                 leader.w + leader.w_dot * dt, leader.v_dot, leader.w_dot)
        s = self.slots[role - 1]
        return desired_posture(leader, s.l, s.phi)

    def step(self, t, pose, role, leader=None, leader_t=None, obstacles=()):
        """One tick. pose (x, y, theta); leader: LeaderState stamped ``leader_t``;
        obstacles: limit_cycle.Obstacle list (static discs and the other robots)."""
        ref = self.desired(t, role, leader, leader_t)
        if ref is None:
            self.avoider.reset()
            return Output(0.0, 0.0, 'waiting')
        errors = tracking_errors(pose, ref.pose)
        decision = self.avoider.step(pose, obstacles, ref)
        if decision.cmd is not None:
            out = Output(*decision.cmd, 'avoiding', ref, errors, decision.obstacle, decision.cycle)
        elif self.tracker.is_stopped(ref):
            return Output(0.0, 0.0, 'holding', ref, errors)
        else:
            v, w, errors = self.tracker.step(pose, ref)
            out = Output(v, w, 'tracking', ref, errors)
        out.v, out.w = self.profile.saturate(out.v, out.w)
        out.v, out.braking = guard(pose, out.v, obstacles, self.profile.radius, self.stop_gap,
                                   self.brake_gain)
        return out

    def leader_state(self, t, pose, v_cmd, w_cmd):
        """The leader's filtered state for ``/team/leader_state`` (thesis Fig. 4.15 remedy)."""
        return self.filter.update(t, pose[0], pose[1], pose[2], v_cmd, w_cmd)
