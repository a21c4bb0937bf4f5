"""formation_control.approach: far from its desired posture a robot drives forward to it at the
profile's speed, blended into eq. 3.12 near it (issue 14); and the formation controller with it."""
import math

import pytest

from formation_control.approach import MODE, Approach
from formation_control.formation_controller import FormationController
from formation_control.kinematics import integrate_unicycle
from formation_control.limit_cycle import Obstacle
from formation_control.posture import LeaderState
from formation_control.profiles import get_profile
from formation_control.scenario import Slot
from formation_control.trajectories import Reference, make_trajectory

DT = 0.02
EPUCK = get_profile('epuck2')
E4_CIRCLE = {'type': 'circle', 'center': [0.0, 0.0], 'radius': 0.4, 'period': 180}
SLOT = Slot(0.15, math.radians(180))      # straight behind the leader, 0.15 m


def ref_at(x, y, theta, v=0.014, w=0.0):
    return Reference(x=x, y=y, theta=theta, v=v, w=w, v_dot=0.0, w_dot=0.0)


def run_follower(gains, pose, t_end, t0=100.0, profile=EPUCK, circle=E4_CIRCLE, slot=SLOT):
    """A follower of a perfect leader on ``circle`` (default E4's, e-puck2) from ``pose``;
    returns the times, slot distances and commands of every tick."""
    fc = FormationController(profile, make_trajectory(circle), [slot], gains)
    traj, t, rows = make_trajectory(circle), t0, []
    while t < t0 + t_end:
        r = traj.sample(t)
        out = fc.step(t, pose, 1, LeaderState(r.x, r.y, r.theta, r.v, r.w, 0.0, 0.0), t)
        d = math.hypot(out.ref.x - pose[0], out.ref.y - pose[1])
        rows.append((t - t0, d, out.v, out.w, out.mode))
        pose, t = integrate_unicycle(*pose, out.v, out.w, DT), t + DT
    return rows


def settled(rows, tol):
    """The first time from which the distance stays within ``tol``, or None."""
    for k, row in enumerate(rows):
        if all(r[1] <= tol for r in rows[k:]):
            return row[0]
    return None


def slot_pose(offset, heading_offset=0.0, t0=100.0, profile=EPUCK, circle=E4_CIRCLE, slot=SLOT):
    """A pose ``offset`` (dx, dy) [m] from the slot at t0, heading the slot's + offset."""
    fc = FormationController(profile, make_trajectory(circle), [slot], {'approach': 0})
    r = make_trajectory(circle).sample(t0)
    s = fc.desired(t0, 1, LeaderState(r.x, r.y, r.theta, r.v, r.w, 0.0, 0.0), t0)
    return (s.x + offset[0], s.y + offset[1], s.theta + heading_offset)


def test_the_share_is_zero_near_one_far_and_continuous():
    a = Approach(v_max=0.13, distance=0.05)
    ref = ref_at(0.0, 0.0, 0.0)
    assert a.share((-0.02, 0.0, 0.0), ref) == 0.0          # within d_near = 0.025 m
    assert a.share((-0.06, 0.0, 0.0), ref) == 1.0          # beyond d_far
    assert a.share((-0.0375, 0.0, 0.0), ref) == pytest.approx(0.5)
    shares = [a.share((-0.001 * k, 0.0, 0.0), ref) for k in range(80)]
    assert max(abs(p - q) for p, q in zip(shares, shares[1:])) < 0.05


def test_it_turns_on_the_spot_towards_a_point_behind_and_never_reverses():
    a = Approach(v_max=0.13, distance=0.05)
    v, w = a.command((0.0, 0.0, 0.0), ref_at(-0.2, 0.01, 0.0))   # the point 0.2 m behind
    assert v == 0.0 and abs(w) > 1.0
    v, w = a.command((0.0, 0.0, 0.0), ref_at(0.2, 0.0, 0.0))     # ahead: full speed, no turn
    assert v == pytest.approx(0.8 * 0.13 + 0.014) and w == pytest.approx(0.0)


@pytest.mark.parametrize('bad', [0.0, -0.1, float('nan'), 'far'])
def test_a_bad_distance_is_refused(bad):
    with pytest.raises(ValueError, match='distance'):
        Approach(v_max=0.13, distance=bad)


@pytest.mark.parametrize('bad', [0.0, 1.2, float('nan'), 'fast'])
def test_a_bad_speed_share_is_refused(bad):
    with pytest.raises(ValueError, match=r'approach_share\) must be a number in \(0, 1\]'):
        Approach(v_max=0.13, distance=0.05, speed_share=bad)


def test_the_generic_approach_closes_at_the_top_speed_far_off():
    """Generic scale (config/profiles.yaml approach_share 1.0): a robot 3 m beside its slot on
    the S4 circle (a robot moving up across the V of s7_lose_three) drives at the wheel limit
    and is within 5 cm in 11.2 s, against 13.2 s at 80 % of it (the e-puck2's share)."""
    s4 = dict(profile=get_profile('generic'), slot=Slot(1.0, math.radians(180)),
              circle={'type': 'circle', 'center': [0.0, 0.0], 'radius': 4.0, 'period': 180})
    s = slot_pose((0.0, 0.0), **s4)
    pose = (s[0] - 3.0 * math.sin(s[2]), s[1] + 3.0 * math.cos(s[2]), s[2])   # 3 m to its left

    def settle(gains):
        rows = run_follower(gains, pose, 40.0, **s4)
        return settled(rows, 0.05), max(row[2] for row in rows)

    (t_top, v_top), (t_share, v_share) = settle({}), settle({'approach_share': 0.8})
    v_max = s4['profile'].max_v
    assert v_top > 0.999 * v_max and v_share < 0.95 * v_max, (v_top, v_share)
    assert t_top < 12.0 and t_top < 0.9 * t_share, (t_top, t_share)


def test_the_default_gains_bring_a_follower_015_m_off_within_1_cm_in_3_s():
    """E4 scale (the slot moves at 0.014 m/s): 0.15 m to the side of the slot. The thesis's
    experimental gains (eps 0.9, b 10) take about a minute."""
    pose = slot_pose((0.0, 0.15))
    fast = run_follower({}, pose, 60.0)          # config/profiles.yaml's e-puck2 defaults
    thesis = run_follower({'eps': 0.9, 'b': 10, 'approach': 0}, pose, 60.0)
    t_fast, t_thesis = settled(fast, 0.01), settled(thesis, 0.01)
    assert t_fast is not None and t_fast < 3.0, t_fast
    assert t_thesis is None or t_thesis > 30.0, t_thesis
    assert any(r[4] == MODE for r in fast) and fast[-1][4] == 'tracking'


def test_a_follower_with_its_slot_behind_turns_round_and_drives_forward():
    """The slot 0.3 m behind, the robot facing away: eq. 3.12 alone (the same gains) drives
    backwards most of the way; the approach turns round, drives forward and arrives sooner."""
    pose = slot_pose((0.0, 0.0), 0.0)
    r = make_trajectory(E4_CIRCLE).sample(100.0)
    pose = (pose[0] + 0.3 * math.cos(r.theta), pose[1] + 0.3 * math.sin(r.theta), pose[2])
    fast = run_follower({}, pose, 60.0)
    alone = run_follower({'approach': 0}, pose, 60.0)
    assert all(row[2] >= 0.0 for row in fast if row[1] > 0.05)
    assert min(row[2] for row in alone) < -0.05
    assert settled(fast, 0.01) < 0.7 * settled(alone, 0.01), (settled(fast, 0.01),
                                                               settled(alone, 0.01))


def test_without_the_approach_the_command_is_eq_3_12s():
    pose = slot_pose((0.0, 0.15))
    fc = FormationController(EPUCK, make_trajectory(E4_CIRCLE), [SLOT], {'approach': 0})
    r = make_trajectory(E4_CIRCLE).sample(100.0)
    out = fc.step(100.0, pose, 1, LeaderState(r.x, r.y, r.theta, r.v, r.w, 0.0, 0.0), 100.0)
    v, w, _ = fc.tracker.step(pose, out.ref)
    assert out.mode == 'tracking' and (out.v, out.w) == EPUCK.saturate(v, w)


class FixedReference:
    """A trajectory whose sample is one reference (a desired posture that stands for a slot)."""

    def __init__(self, ref):
        self.ref = ref

    def sample(self, t):
        return self.ref


def test_a_robot_braked_on_a_cycle_turns_onto_it_instead_of_standing_still():
    """E4 (v_avoid 0.08 m/s): a robot orbiting a failed one at the contact guard's 2 cm gap,
    its heading where the orbit's w (thd' + k the) was 0 but a little into the disc: the guard
    held v at 0, so nothing moved, for good (the geometry of that run, the obstacle at the
    origin). The heading now follows the field at the speed driven: it turns and drives on."""
    ob = Obstacle('robot1', 0.0, 0.0, EPUCK.radius, 'failed')
    pose = (0.056, 0.0705, -0.745)
    ref = ref_at(pose[0] - 0.090, pose[1] - 0.200, -1.71, v=0.0134, w=0.035)
    fc = FormationController(EPUCK, FixedReference(ref), [], {'v_avoid': 0.08, 'delta': 0.05,
                                                              'approach': 0})
    moved, modes = 0.0, []
    for _ in range(int(5.0 / DT)):
        out = fc.step(100.0, pose, 0, None, None, [ob])
        modes.append(out.mode)
        nxt = integrate_unicycle(*pose, out.v, out.w, DT)
        moved += math.hypot(nxt[0] - pose[0], nxt[1] - pose[1])
        pose = nxt
        assert math.hypot(pose[0], pose[1]) > 2 * EPUCK.radius
    assert modes[0] == 'avoiding' and moved > 0.1, (modes[0], moved)
