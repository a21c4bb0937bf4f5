"""formation_control.formation_controller: one robot's role -> desired posture -> avoidance or
tracking -> saturated command (thesis sections 3.2 - 3.6, Algorithm 2)."""
import math

import pytest

from formation_control.formation_controller import LEADER_STATE_TIMEOUT, FormationController
from formation_control.kinematics import integrate_unicycle
from formation_control.limit_cycle import Obstacle
from formation_control.posture import LeaderState, desired_posture
from formation_control.profiles import get_profile
from formation_control.scenario import Slot
from formation_control.tracking import TrackingController, tracking_errors
from formation_control.trajectories import make_trajectory

DT = 0.05                                   # [s] control period
CIRCLE = {'type': 'circle', 'center': [0.0, 0.0], 'radius': 4.0, 'period': 180}
SLOTS = [Slot(1.0, math.radians(135)), Slot(1.0, math.radians(195))]
# explicit gains (S4's), eq. 3.12 alone (the approach: test_approach.py): the tests do not
# depend on the default gains table
GAINS = {'eps': 0.5, 'b': 60.0, 'k': 1.8, 'v_avoid': 0.25, 'approach': 0}
GENERIC = get_profile('generic')


def controller(trajectory=CIRCLE, gains=GAINS, profile=GENERIC):
    return FormationController(profile, make_trajectory(trajectory), SLOTS, gains)


def exact_step(pose, v, w, dt=DT):
    """The robot's exact motion (eq. 3.2) over dt with constant (v, w)."""
    return integrate_unicycle(*pose, v, w, dt)


def leader_on_circle(t):
    """The reference of CIRCLE as a leader state (what a perfect leader publishes)."""
    ref = make_trajectory(CIRCLE).sample(t)
    return LeaderState(ref.x, ref.y, ref.theta, ref.v, ref.w, ref.v_dot, ref.w_dot)


# -- leader ---------------------------------------------------------------------------------
def test_the_leaders_desired_posture_is_the_reference():
    fc = controller()
    for t in (0.0, 12.3, 100.0):
        assert fc.desired(t, 0, None) == make_trajectory(CIRCLE).sample(t)


def test_the_leader_converges_onto_the_trajectory():
    fc = controller()
    pose, t = (4.3, -0.2, math.radians(80)), 0.0     # 0.36 m off, heading 10 deg off
    for _ in range(int(60 / DT)):
        out = fc.step(t, pose, 0)
        pose, t = exact_step(pose, out.v, out.w), t + DT
    ref = make_trajectory(CIRCLE).sample(t)
    assert out.mode == 'tracking'
    assert math.hypot(pose[0] - ref.x, pose[1] - ref.y) < 0.01


# -- follower -------------------------------------------------------------------------------
def test_the_followers_desired_posture_is_its_slot_of_the_leader_state():
    fc = controller()
    leader = leader_on_circle(10.0)
    ref = fc.desired(10.0, 2, leader, 10.0)
    assert ref == desired_posture(leader, SLOTS[1].l, SLOTS[1].phi)


def test_an_older_leader_state_is_extrapolated_along_its_arc():
    """A state stamped 0.4 s ago, moved on along the leader's arc, gives (nearly) the slot of
    the leader's state now: latency does not bend the generated trajectory."""
    fc = controller()
    ref = fc.desired(10.4, 1, leader_on_circle(10.0), 10.0)
    now = desired_posture(leader_on_circle(10.4), SLOTS[0].l, SLOTS[0].phi)
    assert (ref.x, ref.y, ref.theta) == pytest.approx((now.x, now.y, now.theta), abs=1e-6)
    stale = desired_posture(leader_on_circle(10.0), SLOTS[0].l, SLOTS[0].phi)
    assert math.hypot(ref.x - stale.x, ref.y - stale.y) > 0.04     # it did move on


def test_a_follower_with_a_fresh_leader_state_reaches_its_slot():
    fc = controller()
    start = desired_posture(leader_on_circle(0.0), SLOTS[0].l, SLOTS[0].phi)
    pose, t = (start.x + 0.3, start.y - 0.2, start.theta + 0.3), 0.0
    first = fc.step(t, pose, 1, leader_on_circle(t), t)
    assert first.mode == 'tracking' and first.v > 0.0
    for _ in range(int(60 / DT)):
        out = fc.step(t, pose, 1, leader_on_circle(t - 0.02), t - 0.02)    # 20 ms latency
        pose, t = exact_step(pose, out.v, out.w), t + DT
    slot = desired_posture(leader_on_circle(t), SLOTS[0].l, SLOTS[0].phi)
    assert math.hypot(pose[0] - slot.x, pose[1] - slot.y) < 0.01
    assert abs(tracking_errors(pose, slot.pose)[2]) < 0.02


@pytest.mark.parametrize('role,leader,leader_t', [
    (-1, None, None),                                     # no role
    (1, None, None),                                      # no leader state
    (1, 'fresh', 10.0 - LEADER_STATE_TIMEOUT - 0.01),     # older than the timeout
    (1, 'fresh', 10.0 + LEADER_STATE_TIMEOUT + 0.01),     # from the future (time went back)
    (3, 'fresh', 10.0),                                   # beyond the formation's slots
])
def test_waits_without_role_or_fresh_leader_state(role, leader, leader_t):
    fc = controller()
    state = leader_on_circle(10.0) if leader else None
    out = fc.step(10.0, (3.0, 0.5, 1.0), role, state, leader_t)
    assert (out.v, out.w, out.mode) == (0.0, 0.0, 'waiting')
    assert out.ref is None


def test_a_leader_state_just_within_the_timeout_is_followed():
    fc = controller()
    out = fc.step(10.0, (3.0, 0.5, 1.0), 1, leader_on_circle(9.0), 10.0 - LEADER_STATE_TIMEOUT)
    assert out.mode == 'tracking'


def test_a_stopped_reference_holds_still():
    fc = controller({'type': 'line', 'start': [1.0, 1.0], 'heading_deg': 45, 'speed': 0.0})
    out = fc.step(5.0, (0.5, 1.0, 0.0), 0)
    assert (out.v, out.w, out.mode) == (0.0, 0.0, 'holding')
    assert out.errors == pytest.approx(tracking_errors((0.5, 1.0, 0.0), (1.0, 1.0, math.pi / 4)))


# -- avoidance, saturation, contact guard ---------------------------------------------------
def test_avoids_an_obstacle_on_its_path():
    """On the circle 0.3 m before a disc that sits on it (Algorithm 2: inside its region of
    influence, heading for it): the limit cycle's command, with the cycle round the disc."""
    fc = controller()
    t = 135.0 - 0.3 / (2 * math.pi * 4.0 / 180)           # the reference reaches (0, -4) at 135 s
    disc = Obstacle('obstacle0', 0.0, -4.0, 0.14)
    out = fc.step(t, (-0.3, -4.0, 0.0), 0, obstacles=[disc])
    assert out.mode == 'avoiding' and out.obstacle == 'obstacle0'
    assert out.cycle.center == (0.0, -4.0) and out.cycle.rc > 0.14 + GENERIC.radius
    # and it does not drive into it: tracking alone would (the reference is behind the disc)
    pose = (-0.3, -4.0, 0.0)
    for _ in range(int(10 / DT)):
        out = fc.step(t, pose, 0, obstacles=[disc])
        pose, t = exact_step(pose, out.v, out.w), t + DT
        assert math.hypot(pose[0], pose[1] + 4.0) > 0.14 + GENERIC.radius


def test_tracking_without_obstacles_nearby():
    fc = controller()
    far = Obstacle('obstacle0', -4.0, 0.0, 0.14)
    out = fc.step(0.0, (4.0, 0.0, math.pi / 2), 0, obstacles=[far])
    assert out.mode == 'tracking' and out.obstacle == '' and out.cycle is None


def test_saturates_at_the_wheel_limit_keeping_the_curvature():
    fc = controller()
    pose = (5.0, -1.0, math.pi / 2)                       # 1.4 m off the reference
    raw_v, raw_w, _ = TrackingController(eps=GAINS['eps'], b=GAINS['b']).step(
        pose, make_trajectory(CIRCLE).sample(0.0))
    right, left = GENERIC.wheels(raw_v, raw_w)
    assert max(abs(right), abs(left)) > GENERIC.wheel_limit * 1.5     # the law asks for more
    out = fc.step(0.0, pose, 0)
    right, left = GENERIC.wheels(out.v, out.w)
    assert max(abs(right), abs(left)) == pytest.approx(GENERIC.wheel_limit)
    assert out.w / out.v == pytest.approx(raw_w / raw_v)


def test_the_contact_guard_brakes_for_a_disc_ahead():
    fc = controller()
    pose = (4.0, 0.0, math.pi / 2)
    free = fc.step(0.0, pose, 0)
    # a team-mate right ahead, almost touching: closing on it is bounded (safety.guard)
    mate = Obstacle('robot1', 4.0, 2 * GENERIC.radius + 0.03, GENERIC.radius, 'robot')
    out = controller().step(0.0, pose, 0, obstacles=[mate])
    assert out.braking == 'robot1' and 0.0 <= out.v < free.v


# -- leader state ---------------------------------------------------------------------------
def test_leader_state_follows_the_driven_motion():
    """What the leader publishes: its filtered pose and velocities; driven at (v, w) the filter
    settles on them (and on the pose), with their rates near zero."""
    fc = controller()
    pose, v, w = (4.0, 0.0, math.pi / 2), 0.14, 0.035
    for k in range(400):
        s = fc.leader_state(k * DT, pose, v, w)
        pose = exact_step(pose, v, w)
    assert (s.v, s.w) == pytest.approx((v, w), abs=1e-3)
    assert (s.v_dot, s.w_dot) == pytest.approx((0.0, 0.0), abs=1e-3)
    x, y, th = exact_step(pose, -v, -w)                   # the pose of the last update
    assert (s.x, s.y) == pytest.approx((x, y), abs=1e-3)
    assert s.theta == pytest.approx(math.atan2(math.sin(th), math.cos(th)), abs=1e-3)
