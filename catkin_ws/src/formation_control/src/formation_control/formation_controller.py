"""One robot's formation controller: role -> desired posture -> avoidance or tracking -> wheels.

Per tick (a new pose at time t):
* role 0 (leader): the desired posture is the global, time-parametrised reference
  ``trajectory.sample(t)`` (thesis section 3.3). A robot that takes over the lead while a
  failed robot stands on the reference follows, with the approach on, the transitional
  reference of ``lead_transition`` (the reference shifted ahead to a clear point, slowed until
  it merges); otherwise it drives to where the reference is now, and the avoidance keeps it off
  the failed leader, which stays on the floor as an obstacle.
* role k >= 1 (follower): the desired posture of slot k (eq. 3.6 - 3.11, ``posture``) built
  from the leader's filtered state (``/team/leader_state``), extrapolated to t along the
  leader's arc so that message latency does not bend the generated trajectory.
* no role, no leader state, or a stopped reference: hold still (zero command): the tracking
  law needs persistent excitation (thesis_model.md section 2).
Then the limit-cycle avoider (Algorithm 2) decides between its orbit command and the tracking
controller (eq. 3.12), which far from the desired posture is blended with the approach
(``approach``: forward at the profile's speed; mode 'approaching'); the command is saturated at the profile's wheel limit keeping curvature,
and the contact guard (``safety``, not in the thesis) bounds the speed of closing on any disc.
"""
import math
from dataclasses import dataclass
from typing import Optional

from formation_control import approach as approach_mod
from formation_control.kinematics import integrate_unicycle
from formation_control.lead_transition import LeadTransition
from formation_control.limit_cycle import LimitCycleAvoider
from formation_control.posture import LeaderState, LeaderStateFilter, desired_posture
from formation_control.safety import BRAKE_GAIN, STOP_GAP, guard
from formation_control.tracking import TrackingController, tracking_errors
from formation_control.trajectories import Reference

PARKING = 'parking'      # the mode while a standby robot drives to its parking place
PARK_TOLERANCE = 1.0     # [robot radii] a parked robot sets off again beyond this
PARK_APPROACH = 6.0      # [robot radii] the parking approach's distance (its full speed)

LEADER_STATE_TIMEOUT = 1.0   # [s] a follower waits when the leader's state is older


@dataclass
class Output:
    v: float
    w: float
    mode: str                 # tracking | approaching | avoiding | waiting | holding | parking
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

    def __init__(self, profile, trajectory, slots, gains=None, parking=None):
        g = dict(profile.gains)
        g.update(gains or {})
        self.profile = profile
        self.trajectory = trajectory
        self.slots = list(slots)
        self.tracker = TrackingController(eps=g['eps'], b=g['b'])
        # far from the desired posture: forward at the profile's speed (approach.py); 0: off
        d = g.get('approach') or 0.0
        self.approach = None if not d else approach_mod.Approach(
            profile.max_v, float(d), speed_share=float(g['approach_share']))
        # where it waits on standby (parking.py), and the approach that takes it there
        self.parking = parking
        self.parker = approach_mod.Approach(profile.max_v, PARK_APPROACH * profile.radius)
        self.parked = True
        over = {'k': g['k']}
        for key, arg in (('delta', 'delta'), ('eps_c', 'eps_c'), ('hysteresis', 'hysteresis'),
                         ('v_avoid', 'v_nominal'), ('literal_avoidance', 'literal')):
            if key in g:
                over[arg] = g[key]
        if 'delta' in over and 'eps_c' not in over:
            over['eps_c'] = 0.25 * over['delta']
        self.avoider = LimitCycleAvoider.for_profile(profile, **over)
        self.filter = LeaderStateFilter()
        self.role = None            # the role of the previous tick
        self.transition = None      # lead_transition.LeadTransition after a takeover
        self.stop_gap = float(g.get('stop_gap', STOP_GAP))
        self.brake_gain = float(g.get('brake_gain', BRAKE_GAIN))

    def desired(self, t, role, leader: Optional[LeaderState], leader_t=None):
        """The desired posture (a Reference) for ``role`` at t, or None to wait."""
        if role == 0:
            if self.transition is not None and not self.transition.done(t):
                return self.transition.sample(t)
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

    def step(self, t, pose, role, leader=None, leader_t=None, obstacles=(), standby=False):
        """One tick. pose (x, y, theta); leader: LeaderState stamped ``leader_t``;
        obstacles: limit_cycle.Obstacle list (static discs and the other robots); standby: the
        role table lists the robot on standby (it goes to its parking place)."""
        self._take_over(t, role, obstacles)
        ref = self.desired(t, role, leader, leader_t)
        if ref is None and standby and role < 0 and self.parking is not None:
            return self.park(pose, obstacles)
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
            mode = 'tracking'
            if self.approach is not None:
                v, w, share = self.approach.blend(pose, ref, (v, w))
                mode = approach_mod.MODE if share > 0.0 else mode
            out = Output(v, w, mode, ref, errors)
        return self._limit(pose, out, obstacles)

    def _take_over(self, t, role, obstacles):
        """On taking over the lead (role 0 after another role) with the approach on: the
        transitional reference, clear of the failed robots by the avoidance's keep-out radius
        (so that tracking it never engages the avoidance)."""
        if role == 0 and self.role not in (None, 0) and self.approach is not None:
            failed = [o for o in obstacles if o.kind == 'failed']
            clearance = max((self.avoider.keep_out_radius(o) for o in failed), default=0.0)
            self.transition = LeadTransition(self.trajectory, t, [(o.x, o.y) for o in failed],
                                             clearance)
        elif role != 0:
            self.transition = None
        self.role = role

    def _limit(self, pose, out, obstacles):
        """``out`` saturated at the wheel limit, keeping the curvature, and its speed bounded
        by the contact guard (``safety``)."""
        out.v, out.w = self.profile.saturate(out.v, out.w)
        v, out.braking = guard(pose, out.v, obstacles, self.profile.radius, self.stop_gap,
                               self.brake_gain)
        if out.cycle is not None and v < out.v:
            # braking on a cycle: the heading's feed-forward thd' at the speed driven, so that
            # the robot turns onto the field; at the orbit's speed it held a heading into the
            # disc, braked to a standstill there for good (E4, v_avoid 0.08 m/s)
            c = out.cycle
            v, out.w = self.profile.saturate(*self.avoider.orbit_command(pose, c.center, c.rc,
                                                                         c.s, v))
        out.v = v
        return out

    def park(self, pose, obstacles):
        """On standby: forward to the parking place (``approach``, avoiding what is in the
        way), then wait there; it sets off again beyond PARK_TOLERANCE radii of it."""
        x, y, th = self.parking
        spot = Reference(x=x, y=y, theta=th, v=0.0, w=0.0, v_dot=0.0, w_dot=0.0)
        d = math.hypot(x - pose[0], y - pose[1])
        far = PARK_TOLERANCE * self.profile.radius
        self.parked = d <= (far if self.parked else 0.5 * far)
        if self.parked:
            self.avoider.reset()
            return Output(0.0, 0.0, 'waiting')
        decision = self.avoider.step(pose, obstacles, spot)
        if decision.cmd is not None:
            out = Output(*decision.cmd, 'avoiding', spot, (0.0, 0.0, 0.0), decision.obstacle,
                         decision.cycle)
        else:
            out = Output(*self.parker.command(pose, spot), PARKING, spot)
        return self._limit(pose, out, obstacles)

    def leader_state(self, t, pose, v_cmd, w_cmd):
        """The leader's filtered state for ``/team/leader_state`` (thesis Fig. 4.15 remedy)."""
        return self.filter.update(t, pose[0], pose[1], pose[2], v_cmd, w_cmd)
