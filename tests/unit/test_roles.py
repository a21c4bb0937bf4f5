"""Tests of formation_control.roles: thesis Algorithm 3 (section 4.3 cases) and the periodic switch.

Cases follow docs/thesis_model.md sections 5 and 6; the random test checks the invariants
against a queue model (members in role order followed by standby).
"""
import importlib.util
import random
import sys

import pytest

from formation_control import roles
from formation_control.roles import (NO_ROLE, VACANT, RoleAssigner, RoleConflict, RoleTable,
                                     RoleTableError, check_invariants, close_up, role_conflict)

R = ['robot%d' % i for i in range(8)]
R0, R1, R2, R3, R4, R5 = R[:6]


def team(n_roles=4, robots=4, mode='failover', roster=None):
    """An assigner with robot0..robot{robots-1} joined one at a time (the thesis's launch order)."""
    a = RoleAssigner(n_roles, roster or R, mode)
    for r in R[:robots]:
        a.join([r])
    return a


def slots(*names):
    return tuple(names)


# -- the rospy-free rule ---------------------------------------------------------------------

def test_module_imports_with_rospy_blocked(monkeypatch):
    monkeypatch.setitem(sys.modules, 'rospy', None)     # any `import rospy` now raises
    spec = importlib.util.spec_from_file_location('roles_no_ros', roles.__file__)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.RoleAssigner(2, ['a', 'b']).join(['a']).leader == 'a'


# -- joining (Algorithm 3, lines 4-5) ---------------------------------------------------------

def test_sequential_launch_gives_roles_in_launch_order():
    a = team()
    t = a.table
    assert t.slots == slots(R0, R1, R2, R3)
    assert [t.role_of(r) for r in R[:4]] == [0, 1, 2, 3]
    assert t.leader == R0 and t.members == slots(R0, R1, R2, R3)
    assert t.epoch == 4 and t.standby == ()
    check_invariants(t, R)


def test_simultaneous_joins_take_roster_order():
    a = RoleAssigner(4, R)
    t = a.join([R3, R1, R2])                     # one instant, any order given
    assert t.slots == slots(R1, R2, R3, VACANT)
    assert t.epoch == 1                          # one change, one epoch
    t = a.join([R0])
    assert t.slots == slots(R1, R2, R3, R0)      # a later joiner goes to the back


def test_update_joins_in_given_order_and_roster_order_otherwise():
    a = RoleAssigner(4, R)
    t = a.update({R0, R1, R2}, joined_order=[R2, R0])
    assert t.slots == slots(R2, R0, R1, VACANT)  # R1 not in joined_order: after the listed ones
    b = RoleAssigner(4, R)
    assert b.update({R2, R0, R1}).slots == slots(R0, R1, R2, VACANT)


def test_roster_order_is_the_tie_break_not_the_name():
    roster = ['zeta', 'alpha', 'mid']
    a = RoleAssigner(3, roster)
    assert a.join(['mid', 'alpha', 'zeta']).slots == slots('zeta', 'alpha', 'mid')


def test_fewer_robots_than_roles_leaves_trailing_roles_vacant():
    a = team(n_roles=4, robots=2)
    t = a.table
    assert t.slots == slots(R0, R1, VACANT, VACANT)
    assert t.occupied == 2 and t.n_roles == 4
    assert t.role_of(R2) == NO_ROLE
    a.fail([R0])
    assert a.table.slots == slots(R1, VACANT, VACANT, VACANT)
    a.fail([R1])
    assert a.table.slots == (VACANT,) * 4 and a.table.leader is None


# -- failures: thesis section 4.3 -------------------------------------------------------------

def test_fail_role0_role1_leads_2_to_1_3_to_2():
    a = team()
    t = a.fail([R0])
    assert t.slots == slots(R1, R2, R3, VACANT)
    assert t.leader == R1
    assert (t.role_of(R2), t.role_of(R3)) == (1, 2)
    assert t.role_of(R0) == NO_ROLE


def test_fail_role1_leader_keeps_2_to_1_3_to_2():
    t = team().fail([R1])
    assert t.slots == slots(R0, R2, R3, VACANT)


def test_fail_role2_only_role3_moves_up():
    t = team().fail([R2])
    assert t.slots == slots(R0, R1, R3, VACANT)


def test_fail_role3_nobody_moves():
    a = team()
    before = a.table
    t = a.fail([R3])
    assert t.slots == slots(R0, R1, R2, VACANT)
    assert all(t.role_of(r) == before.role_of(r) for r in (R0, R1, R2))
    assert t.epoch == before.epoch + 1


def test_fail_roles_2_1_0_in_turn_role3_climbs_to_leader():
    a = team()
    seen = [a.table.role_of(R3)]
    for role in (2, 1, 0):
        a.fail([a.table.slots[role]])
        seen.append(a.table.role_of(R3))
        check_invariants(a.table, R)
    assert seen == [3, 2, 1, 0]
    assert a.table.slots == slots(R3, VACANT, VACANT, VACANT)


@pytest.mark.parametrize('failed_role', [0, 1, 2, 3])
def test_recovered_robot_rejoins_on_last_role_never_its_old_one(failed_role):
    a = team()
    robot = a.table.slots[failed_role]
    a.fail([robot])
    assert a.table.role_of(robot) == NO_ROLE
    t = a.join([robot])
    assert t.role_of(robot) == 3                 # roles 0-2 were occupied: it takes role 3
    assert t.occupied == 4


def test_recovered_former_leader_follows_new_leader():
    a = team()
    a.fail([R0])
    t = a.join([R0])
    assert t.slots == slots(R1, R2, R3, R0)
    assert role_conflict([(r, t.role_of(r), t.epoch) for r in t.robots]) == []


def test_several_vacancies_at_once_close_up_keeping_order():
    a = team(n_roles=6, robots=6)
    t0 = a.table
    t = a.fail([R1, R3])                         # roles 1 and 3 vacant in one instant
    assert t.slots == slots(R0, R2, R4, R5, VACANT, VACANT)
    # robot below a vacancy moves up by the number of vacancies above it
    for r in (R0, R2, R4, R5):
        above = sum(1 for v in (1, 3) if v < t0.role_of(r))
        assert t.role_of(r) == t0.role_of(r) - above
    assert t.epoch == t0.epoch + 1               # one table for both failures


def test_leader_and_successor_fail_together():
    t = team().fail([R0, R1])
    assert t.slots == slots(R2, R3, VACANT, VACANT)


def test_update_fails_missing_and_joins_new_in_one_epoch():
    a = team()
    e = a.table.epoch
    t = a.update({R1, R2, R3, R4})               # R0 gone, R4 new at the same instant
    assert t.slots == slots(R1, R2, R3, R4)
    assert t.epoch == e + 1


def test_close_up_counts_vacancies_above():
    assert close_up(('a', '', 'b', 'c', '', 'd'), {'c'}) == ('a', 'b', 'd', '', '', '')
    assert close_up(('a', 'b'), set()) == ('a', 'b')


# -- standby (more robots than roles) ----------------------------------------------------------

def test_extra_robots_wait_in_standby_in_join_order():
    a = team(n_roles=3, robots=3)
    a.join([R5])
    t = a.join([R4, R3])
    assert t.slots == slots(R0, R1, R2)
    assert t.standby == slots(R5, R3, R4)        # join order; simultaneous ones in roster order
    check_invariants(t, R)


def test_standby_steps_in_at_the_back_before_new_joiners():
    a = team(n_roles=3, robots=5)                # R3, R4 on standby
    assert a.table.standby == slots(R3, R4)
    t = a.fail([R0])
    assert t.slots == slots(R1, R2, R3) and t.standby == slots(R4,)
    t = a.update({R1, R2, R3, R4, R5} - {R2})    # R2 fails while R5 joins: R4 goes first
    assert t.slots == slots(R1, R3, R4) and t.standby == slots(R5,)
    t = a.fail([R1, R3])
    assert t.slots == slots(R4, R5, VACANT) and t.standby == ()


def test_failed_standby_robot_leaves_without_moving_anyone():
    a = team(n_roles=2, robots=4)
    t = a.fail([R2])
    assert t.slots == slots(R0, R1) and t.standby == slots(R3,)


def test_rotation_leaves_standby_unaffected():
    a = team(n_roles=3, robots=5, mode='rotate')
    t = a.rotate()
    assert t.slots == slots(R1, R2, R0) and t.standby == slots(R3, R4)


# -- periodic switch (section 6) ---------------------------------------------------------------

def test_rotation_three_robots_s3_4():
    """S3-4: T = 180 s, switch every T/3: robot0, robot1, robot2 lead one third each."""
    period, n = 180.0, 3
    a = team(n_roles=3, robots=3, mode='rotate')
    leaders = []
    for k in range(n):
        t_k = k * period / n
        if k:
            a.rotate()
        leaders.append((t_k, a.table.leader))
    assert leaders == [(0.0, R0), (60.0, R1), (120.0, R2)]
    # slots in role order: role 1 at 210 deg, role 2 at 150 deg; the robot on 210 deg leads next
    bearing = {1: 210, 2: 150}
    a = team(n_roles=3, robots=3, mode='rotate')
    on_210 = a.table.slots[[r for r, b in bearing.items() if b == 210][0]]
    assert a.rotate().leader == on_210
    a.rotate()
    assert a.rotate().slots == slots(R0, R1, R2)  # after n switches, back to the start


def test_rotation_four_robots_e3_2_per_lap():
    """E3-2: after each lap the robot at 270 deg leads, 225 -> 270, 180 -> 225, leader -> 180."""
    bearing = {1: 270, 2: 225, 3: 180}           # role -> slot bearing (deg)
    a = team(n_roles=4, robots=4, mode='rotate')
    for lap in range(4):
        before = a.table
        at = {bearing[k]: before.slots[k] for k in (1, 2, 3)}
        t = a.rotate()
        assert t.leader == at[270]
        assert t.slots[1] == at[225]             # 225 deg moves to 270 deg
        assert t.slots[2] == at[180]             # 180 deg moves to 225 deg
        assert t.slots[3] == before.leader       # former leader takes 180 deg
        assert t.epoch == before.epoch + 1
    assert a.table.slots == slots(R0, R1, R2, R3)
    assert a.table.mode == 'rotate'


def test_rotation_is_role_minus_one_mod_m():
    a = team(n_roles=5, robots=5, mode='rotate')
    before = a.table
    t = a.rotate()
    for r in before.members:
        assert t.role_of(r) == (before.role_of(r) - 1) % 5


def test_rotation_after_failure_cycles_the_occupied_roles_only():
    a = team(mode='rotate')
    a.fail([R1])                                 # [R0, R2, R3, ""]
    t = a.rotate()
    assert t.slots == slots(R2, R3, R0, VACANT)  # former leader to the last OCCUPIED role
    t = a.rotate()
    assert t.slots == slots(R3, R0, R2, VACANT)
    t = a.join([R1])                             # the recovered robot joins behind
    assert t.slots == slots(R3, R0, R2, R1)


def test_rotation_with_fewer_than_two_robots_is_a_noop():
    a = team(robots=1, mode='rotate')
    t = a.table
    assert a.rotate() is t
    assert RoleAssigner(3, R, 'rotate').rotate().epoch == 0


# -- unknown robots ----------------------------------------------------------------------------

def test_unknown_robot_is_ignored_and_reported():
    a = team()
    t = a.table
    assert a.join(['intruder']) is t             # no change, same epoch
    assert 'intruder' in a.ignored
    assert a.update(set(R[:4]) | {'ghost'}) is t
    assert a.ignored == {'intruder', 'ghost'}
    assert a.fail(['nobody']) is t
    t2 = a.join(['stranger', R4])                # the roster robot still joins
    assert t2.slots == slots(R0, R1, R2, R3) and t2.standby == slots(R4,)
    assert 'stranger' not in t2.robots


def test_constructor_rejects_bad_arguments():
    with pytest.raises(ValueError):
        RoleAssigner(0, R)
    with pytest.raises(ValueError):
        RoleAssigner(3, ['a', 'a'])
    with pytest.raises(ValueError):
        RoleAssigner(3, ['a', ''])
    with pytest.raises(ValueError):
        RoleAssigner(3, R, mode='round_robin')
    with pytest.raises(ValueError):
        RoleTable(0, ('a',), (), 'other')


# -- epochs --------------------------------------------------------------------------------------

def test_epoch_unchanged_on_noops_and_monotonic_otherwise():
    a = team()
    t = a.table
    assert a.join([R2]) is t                     # already on a role
    assert a.fail([R5]) is t                     # not in the table
    assert a.update(set(R[:4])) is t             # same alive set
    assert a.fail([]) is t and a.join([]) is t
    epochs = [t.epoch]
    for op in (lambda: a.fail([R2]), lambda: a.join([R2]), a.rotate,
               lambda: a.update({R0, R1}), lambda: a.join([R2, R3])):
        epochs.append(op().epoch)
    assert epochs == list(range(epochs[0], epochs[0] + 6))


def test_role_table_accepts_lists_and_is_hashable():
    t = RoleTable(3, ['a', 'b', ''], [], 'rotate')
    assert t.slots == ('a', 'b', '') and hash(t) == hash(RoleTable(3, ('a', 'b', ''), (), 'rotate'))
    assert t.role_of('') == NO_ROLE and t.role_of('b') == 1


# -- invariants and conflicts ------------------------------------------------------------------

@pytest.mark.parametrize('bad', [
    RoleTable(1, ('a', 'a', ''), ()),            # duplicate robot
    RoleTable(1, ('a', '', 'b'), ()),            # not a contiguous prefix
    RoleTable(1, ('', 'a', 'b'), ()),            # leader vacant while followers hold roles
    RoleTable(1, ('a', 'b'), ('a',)),            # in slots and standby
    RoleTable(1, ('a', 'b'), ('c', 'c')),        # duplicate in standby
    RoleTable(1, ('a', ''), ('c',)),             # standby while a role is free
    RoleTable(-1, ('a',), ()),                   # negative epoch
])
def test_check_invariants_rejects(bad):
    with pytest.raises(ValueError):
        check_invariants(bad)


def test_check_invariants_accepts_and_checks_roster():
    good = RoleTable(2, ('a', 'b', ''), ())
    assert check_invariants(good) is good
    with pytest.raises(RoleTableError):
        check_invariants(good, roster=['a'])


def test_role_conflict_finds_same_role_same_epoch_pairs():
    hb = [('robot0', 0, 5), ('robot1', 0, 6), ('robot1', 1, 5), ('robot2', 1, 5),
          ('robot3', 1, 5), ('robot4', -1, 5), ('robot5', -1, 5), ('robot1', 1, 5)]
    got = role_conflict(hb)
    assert got == [RoleConflict(5, 1, ('robot1', 'robot2')),
                   RoleConflict(5, 1, ('robot1', 'robot3')),
                   RoleConflict(5, 1, ('robot2', 'robot3'))]
    assert role_conflict([('a', 0, 1), ('a', 0, 1), ('b', 0, 2), ('c', -1, 1), ('d', -1, 1)]) == []


# -- restore after a role-manager restart -----------------------------------------------------

def claims_of(table):
    return {r: (table.role_of(r), table.epoch) for r in table.robots}


def test_restore_consistent_claims_keeps_table_and_epoch():
    a = team(n_roles=3, robots=4)
    a.fail([R1])
    live = a.table
    b = RoleAssigner(3, R)
    t = b.from_heartbeats(claims_of(live))
    assert t.slots == live.slots and t.epoch == live.epoch
    assert set(t.standby) == set(live.standby)
    # the restored assigner continues where the old one stopped
    assert b.fail([R0]).epoch == live.epoch + 1 and b.table.slots == slots(R2, R3, VACANT)


def test_restore_resolves_a_conflicting_claim_and_bumps_epoch():
    claims = {R0: (0, 7), R1: (1, 7), R2: (1, 7), R3: (2, 7)}   # R1 and R2 both on role 1
    assert role_conflict([(r, c[0], c[1]) for r, c in claims.items()])
    t = RoleAssigner(4, R).from_heartbeats(claims)
    check_invariants(t, R)
    assert t.slots == slots(R0, R1, R3, R2)      # roster order keeps role 1, R2 goes to the back
    assert t.epoch == 8
    assert role_conflict([(r, t.role_of(r), t.epoch) for r in t.robots]) == []


def test_restore_highest_epoch_wins_stale_claim_fills_the_gap():
    # R0 failed at epoch 6 -> 7; R2 missed epoch 7 and still claims its old role 2 at epoch 6
    claims = {R1: (0, 7), R2: (2, 6), R3: (2, 7)}
    t = RoleAssigner(4, R).from_heartbeats(claims)
    assert t.slots == slots(R1, R2, R3, VACANT)
    assert t.epoch == 8                          # R2 must switch: the table differs from claims


def test_restore_closes_gaps_and_adds_new_robots_at_the_back():
    claims = {R0: (0, 4), R3: (3, 4), R4: (-1, 0), 'ghost': (1, 9)}
    b = RoleAssigner(4, R)
    t = b.from_heartbeats(claims, last_epoch=5)
    assert t.slots == slots(R0, R3, R4, VACANT)
    assert t.epoch == 6                          # above the last published epoch
    assert 'ghost' in b.ignored
    # a standby robot of the last table does not jump into a gap either
    t = RoleAssigner(4, R).from_heartbeats({R0: (0, 3), R2: (2, 3), R5: (-1, 3)})
    assert t.slots == slots(R0, R2, R5, VACANT) and t.epoch == 4


def test_restore_standby_and_overflow():
    claims = {R0: (0, 3), R1: (1, 3), R2: (-1, 3), R3: (-1, 1), R4: (5, 3)}
    t = RoleAssigner(2, R).from_heartbeats(claims)
    assert t.slots == slots(R0, R1)
    assert t.standby == slots(R4, R2, R3)        # invalid role first (stale), then standby, new
    assert t.epoch == 4


def test_restore_without_claims_is_an_empty_table():
    assert RoleAssigner(3, R).from_heartbeats({}).slots == (VACANT,) * 3
    assert RoleAssigner(3, R).from_heartbeats({}, last_epoch=9).epoch == 10


def test_restore_on_a_live_assigner_never_lowers_the_epoch():
    a = team()
    e = a.table.epoch
    t = a.from_heartbeats({R1: (0, 1), R2: (1, 1)})
    assert t.slots == slots(R1, R2, VACANT, VACANT) and t.epoch == e + 1


# -- random property test ------------------------------------------------------------------------

def model_table(order, n):
    """Queue model: alive robots in order (members in role order, then standby)."""
    members = order[:n]
    return tuple(members) + (VACANT,) * (n - len(members)), tuple(order[n:])


@pytest.mark.parametrize('seed', [0, 1, 2])
def test_random_operations_keep_invariants(seed):
    rng = random.Random(seed)
    roster = ['r%d' % i for i in range(7)] + ['stranger']
    known = roster[:7]
    for n_roles in (1, 3, 4, 6):
        a = RoleAssigner(n_roles, known, mode=rng.choice(['failover', 'rotate']))
        order = []                               # the model
        for _ in range(700):
            before = a.table
            op = rng.random()
            if op < 0.35:                        # fail 1-3 robots, known or not
                batch = rng.sample(roster, rng.randint(1, 3))
                t = a.fail(batch)
                survivors_before = [r for r in before.robots if r not in batch]
                # failures keep the relative order of the survivors (slots then standby)
                assert [r for r in t.robots if r in survivors_before] == survivors_before
                assert t.robots == tuple(survivors_before)
                for r in t.members:
                    if before.role_of(r) >= 0:   # a member never moves down
                        assert t.role_of(r) <= before.role_of(r)
                order = [r for r in order if r not in batch]
            elif op < 0.75:                      # join 1-3 robots at once
                batch = rng.sample(roster, rng.randint(1, 3))
                t = a.join(batch)
                new = [r for r in known if r in batch and r not in order]
                order += new
                for r in before.members:         # joiners never displace anyone
                    assert t.role_of(r) == before.role_of(r)
                if new and t.role_of(new[0]) >= 0:
                    assert t.role_of(new[0]) == before.occupied
            elif op < 0.9:
                t = a.rotate()
                m = min(len(order), n_roles)
                if m >= 2:
                    order = order[1:m] + order[:1] + order[m:]
                    assert t.standby == before.standby
            else:                                # update to a random alive set
                alive = set(rng.sample(roster, rng.randint(0, len(roster))))
                t = a.update(alive)
                order = [r for r in order if r in alive]
                order += [r for r in known if r in alive and r not in order]
            check_invariants(t, known)
            assert (t.slots, t.standby) == model_table(order, n_roles)
            assert 'stranger' not in t.robots
            changed = not t.same_assignment(before)
            assert t.epoch == before.epoch + (1 if changed else 0)
            assert role_conflict([(r, t.role_of(r), t.epoch) for r in t.robots]) == []
        # a restarted manager rebuilds the same assignment from the team's heartbeats
        last = a.table
        b = RoleAssigner(n_roles, known)
        r = b.from_heartbeats(claims_of(last))
        assert r.slots == last.slots and sorted(r.standby) == sorted(last.standby)
        assert r.epoch == last.epoch


def test_random_restore_always_satisfies_invariants():
    rng = random.Random(42)
    roster = ['r%d' % i for i in range(6)]
    for _ in range(2000):
        n = rng.randint(1, 5)
        claims = {r: (rng.randint(-1, n), rng.randint(0, 3))
                  for r in rng.sample(roster, rng.randint(0, 6))}
        last = rng.randint(0, 4)
        t = RoleAssigner(n, roster).from_heartbeats(claims, last_epoch=last)
        check_invariants(t, roster)
        assert set(t.robots) == set(claims)
        top = max([e for _, e in claims.values()] + [0])
        assert t.epoch >= max(top, last)
        assert role_conflict([(r, t.role_of(r), t.epoch) for r in t.robots]) == []
        if t.epoch == top:                       # republished as is: nobody has to change
            assert all(claims[r] == (t.role_of(r), top) for r in claims)
        # every role claimed at the top epoch stays occupied (roles are only ever closed up)
        kept = {c[0] for c in claims.values() if c[1] == top and 0 <= c[0] < n}
        assert t.occupied >= min(n, len(kept))

