"""formation_sim.lockstep: when the simulator may advance time (~sync, ~wait_for_team)."""
from formation_sim.lockstep import Lockstep, TeamWait


def poses(ls, t, robots=('a', 'b')):
    for r in robots:
        ls.on_poses(r, t)


def team(*robots, timeout=1.0):
    ls = Lockstep(True, timeout)
    for r in robots:
        ls.on_command(r)
    return ls


def test_waits_for_every_active_robot_and_only_for_them():
    ls = team('a', 'b')
    assert not ls.blocked()
    poses(ls, 0.1, ('a', 'b', 'c'))           # c never sent a command: not waited for
    assert ls.awaiting == {'a', 'b'} and ls.blocked()
    ls.on_command('a')
    assert ls.blocked()
    ls.on_command('b')
    assert not ls.blocked()
    assert ls.waiting(5.0) is False and ls.end_wait() == ([], False)


def test_a_silent_robot_is_no_longer_waited_for_after_the_timeout():
    ls = team('a', 'b', timeout=1.0)
    poses(ls, 0.1)
    ls.on_command('a')
    assert ls.waiting(10.0)                   # the wait begins: deadline 11.0 wall
    assert ls.waiting(10.99)
    assert not ls.waiting(11.0)
    assert ls.end_wait() == (['b'], False)
    assert ls.active == {'a'}
    poses(ls, 0.2)
    ls.on_command('a')
    assert not ls.blocked()                   # b (killed) holds nothing any more


def test_a_robot_is_waited_for_again_once_it_sends_again():
    ls = team('a', 'b')
    poses(ls, 0.1)
    ls.on_command('a')
    ls.waiting(0.0)
    assert not ls.waiting(2.0)
    ls.end_wait()
    ls.on_command('b')                        # b's controller is back
    poses(ls, 0.2)
    assert ls.awaiting == {'a', 'b'}


def test_each_wait_has_its_own_deadline():
    ls = team('a')
    poses(ls, 0.1)
    assert ls.waiting(0.0)
    ls.on_command('a')
    assert not ls.waiting(0.5)
    ls.end_wait()
    poses(ls, 0.2)
    assert ls.waiting(100.0) and ls.waiting(100.9)   # a new second from the new wait's start


def test_role_manager_must_have_heard_each_robot_up_to_its_pose_stamp():
    ls = team('a', 'b')
    assert not ls.manager_behind()            # no report yet: no role manager to wait for
    ls.on_heard(['a', 'b'], [0.0, 0.0])
    poses(ls, 0.2)
    ls.on_command('a')
    ls.on_command('b')
    assert ls.manager_behind() and ls.blocked()
    ls.on_heard(['a', 'b'], [0.2, 0.1])
    assert ls.manager_behind()                # b heard up to 0.10 only
    ls.on_heard(['a', 'b'], [0.2, 0.19])
    assert ls.manager_behind()                # no slack: the heartbeat of this very tick
    ls.on_heard(['a', 'b'], [0.2, 0.2 - 1e-9])   # (stamps through float64 and back)
    assert not ls.manager_behind() and not ls.blocked()
    ls.on_heard(['a'], [0.2])                 # b missing from the report: behind
    assert ls.manager_behind()


def test_a_robot_sent_no_pose_owes_no_heartbeat():
    ls = team('a', 'b')
    ls.on_heard(['a', 'b'], [0.0, 0.0])
    ls.on_poses('a', 0.2)                     # b's localization dropped: no pose of 0.2
    ls.on_command('a')
    ls.on_heard(['a', 'b'], [0.2, 0.0])
    assert not ls.blocked()


def test_with_ticks_a_robot_sent_no_pose_owes_its_heartbeat_of_the_tick():
    """Its NO_POSE must reach the role manager at a fixed tick, not when its heartbeat thread
    happens to run (a loaded machine moved the first NO_POSE of faults.yaml by 0.2 s)."""
    ls = team('a', 'b')
    ls.on_heard(['a', 'b'], [0.0, 0.0])
    ls.on_poses('a', 0.2)                     # b's localization dropped: no pose of 0.2
    ls.on_tick(0.2, ['a'])
    ls.on_command('a')
    ls.on_heard(['a', 'b'], [0.2, 0.0])
    assert ls.manager_behind()                # b's heartbeat of 0.2 not read yet
    ls.on_heard(['a', 'b'], [0.2, 0.2])
    assert not ls.blocked()
    ls.on_poses('a', 0.3)
    ls.on_tick(0.3, ['a'])
    ls.on_command('a')
    ls.on_heard(['a', 'b'], [0.3, 0.2])
    assert ls.waiting(0.0) and ls.waiting(0.9)
    assert not ls.waiting(1.0, alive=lambda r: r != 'b')     # b killed meanwhile: given up
    assert ls.end_wait() == (['b'], False)


def test_with_ticks_the_role_manager_must_have_decided_at_the_tick():
    """README "Tick order": once the role manager reports ticks, time waits until it decided
    the roles at the tick just released; its epoch goes out with the next tick."""
    ls = team('a')
    assert ls.on_tick(0.1) == -1              # no report: act on the newest table
    ls.on_heard(['a'], [0.1], tick=-1.0, epoch=1)   # not following ticks (yet)
    assert not ls.blocked()
    ls.on_heard(['a'], [0.1], tick=0.1, epoch=1)
    ls.on_poses('a', 0.2)
    assert ls.on_tick(0.2) == 1
    ls.on_command('a')
    ls.on_heard(['a'], [0.2], tick=0.1, epoch=1)
    assert ls.manager_behind()                # heartbeats read, the tick not decided
    ls.on_heard(['a'], [0.2], tick=0.2, epoch=2)
    assert not ls.blocked()
    assert ls.on_tick(0.3) == 2
    ls.on_heard(['a'], [0.2], tick=0.3, epoch=0)   # a restarted manager: the epoch stays
    assert ls.on_tick(0.4) == 2


def test_a_role_manager_that_does_not_catch_up_is_given_up_until_its_next_report():
    ls = team('a')
    ls.on_heard(['a'], [0.0])
    poses(ls, 1.0, ('a',))
    ls.on_command('a')
    assert ls.waiting(0.0) and ls.waiting(0.9) and not ls.waiting(1.0)
    assert ls.end_wait() == ([], True)
    assert not ls.blocked()                   # restarting role manager: not waited for
    ls.on_heard(['a'], [0.5])                 # it reports again, still behind
    assert ls.blocked()


def test_disabled_lockstep_never_holds_time():
    ls = Lockstep(False)
    ls.on_command('a')
    ls.on_heard(['a'], [0.0])
    ls.on_poses('a', 5.0)
    assert not ls.blocked()


def test_team_wait_ends_once_when_the_last_robot_is_heard():
    tw = TeamWait(['a', 'b', 'c'], deadline=60.0)
    for r in ('a', 'a', 'c'):
        tw.heard(r)
        assert tw.over(1.0) is None
    tw.heard('b')
    assert tw.over(1.0) == [] and tw.done
    tw.heard('b')                             # a late heartbeat does not start time twice
    assert tw.over(2.0) is None and tw.over(100.0) is None


def test_team_wait_gives_up_at_the_deadline_naming_the_silent_robots():
    tw = TeamWait(['a', 'b', 'c'], deadline=60.0)
    tw.heard('b')
    assert tw.over(59.0) is None and tw.over(60.0) is None
    assert tw.over(60.5) == ['a', 'c'] and tw.done
    tw.heard('a')
    tw.heard('c')
    assert tw.over(61.0) is None


def test_team_wait_of_an_empty_team_ends_at_once():
    assert TeamWait([], 60.0).over(0.0) == []


def test_a_stalled_robot_is_waited_for_past_the_timeout_while_its_node_is_alive():
    """A stall slows simulated time and never removes a robot: past the timeout the robot whose
    connection is open (stalled) is still waited for; the one whose connection closed
    (killed) is given up."""
    ls = team('a', 'b', 'c', timeout=1.0)
    poses(ls, 0.1, ('a', 'b', 'c'))
    ls.on_command('a')
    alive = {'a': True, 'b': True, 'c': False}.get
    assert ls.waiting(10.0, alive)
    assert ls.waiting(12.0, alive)            # c given up, b (stalled) still waited for
    assert ls.active == {'a', 'b'} and ls.awaiting == {'b'}
    assert ls.waiting(40.0, alive)            # as long as it takes
    ls.on_command('b')                        # b resumes and answers
    assert not ls.waiting(40.1, alive)
    assert ls.end_wait() == (['c'], False)
    assert ls.active == {'a', 'b'}


def test_a_robot_whose_link_closed_is_given_up_with_the_next_poses_not_after_a_stall():
    """A killed controller's connection has closed when its next pose goes out: it owes no
    answer (before, time stalled for the timeout first, and in that stall a team-mate's driver
    status went 0.7 s of wall time unread)."""
    ls = team('a', 'b', timeout=1.0)
    poses(ls, 0.1, ('a', 'b'))
    ls.on_command('a')
    ls.on_command('b')
    assert not ls.waiting(10.0)
    ls.end_wait()
    ls.on_poses('a', 0.2, True)
    ls.on_poses('b', 0.2, False)              # b's link closed
    assert ls.active == {'a'} and ls.awaiting == {'a'}
    ls.on_command('a')
    assert not ls.waiting(10.01, lambda name: name == 'a')
    assert ls.end_wait() == (['b'], False)


def test_a_killed_robot_whose_last_answer_came_without_its_heartbeat_is_given_up():
    """A controller killed while time runs: its stop on shutdown answers the tick, but its
    heartbeat topic had closed first, so the role manager never hears it at that tick. Past the
    timeout the robot whose link closed is given up, and the manager is no longer behind."""
    ls = team('a', 'b', timeout=1.0)
    ls.on_heard(['a', 'b'], [0.0, 0.0])
    poses(ls, 0.1, ('a', 'b'))
    ls.on_command('a')
    ls.on_command('b')                        # b's stop, sent as it was killed
    ls.on_heard(['a', 'b'], [0.1, 0.0])       # b's heartbeat of 0.1 never came
    alive = {'a': True, 'b': False, '/team/role_manager': True}.get
    assert ls.waiting(10.0, alive)            # within the timeout: waited for
    assert not ls.waiting(11.0, alive)        # past it: b gone, the manager up to date
    assert ls.end_wait() == (['b'], False) and ls.active == {'a'}


def test_a_stalled_role_manager_is_waited_for_and_a_dead_one_given_up():
    ls = team('a')
    ls.on_heard(['a'], [0.0])
    poses(ls, 1.0, ('a',))
    ls.on_command('a')                        # answered, but the manager has not heard it
    assert ls.waiting(0.0, lambda name: True)
    assert ls.waiting(5.0, lambda name: True)             # stalled manager: wait
    assert not ls.waiting(5.1, lambda name: name != '/team/role_manager')   # gone: give up
    assert ls.end_wait() == ([], True)
    assert not ls.blocked()                   # until its next report


def test_a_linked_controller_is_waited_for_from_its_first_pose():
    """At the start no robot has answered yet: a robot whose controller is linked is waited for
    from its first pose on, so time does not run ahead before its first answer."""
    ls = Lockstep(True, 1.0)
    ls.on_poses('a', 0.0, connected=True)
    ls.on_poses('b', 0.0, connected=False)    # not linked (yet): not waited for
    assert ls.active == {'a'} and ls.awaiting == {'a'} and ls.blocked()
    ls.on_command('a')
    assert not ls.blocked()
    assert not Lockstep(False, 1.0).blocked()


# -- camera mode: the localization's report on each image (lockstep.on_frame / on_localized) --

def test_an_image_holds_time_until_its_report_and_the_seen_robots_answers():
    ls = team('a', 'b')
    ls.on_frame(0.1, ('a', 'b'), lambda r: True)
    assert ls.blocked() and ls.awaiting == {'a', 'b'} and ls.frame_due == 0.1
    ls.on_command('a')                        # a answers before the report arrives
    assert ls.blocked()
    ls.on_localized(0.1, ['a', 'b'])          # b was seen: it still owes its answer
    assert ls.frame_due is None and ls.awaiting == {'b'} and ls.blocked()
    ls.on_command('b')
    assert not ls.blocked()


def test_a_robot_the_camera_did_not_see_owes_no_answer():
    ls = team('a', 'b')
    ls.on_frame(0.1, ('a', 'b'), lambda r: True)
    ls.on_localized(0.1, ['a'])               # b out of view (or covered): no pose, no answer
    assert ls.awaiting == {'a'}
    ls.on_command('a')
    assert not ls.blocked()
    assert ls.active == {'a', 'b'}            # b is still waited for at the next image it is in


def test_an_older_report_does_not_release_a_newer_image():
    ls = team('a')
    ls.on_frame(0.2, ('a',), lambda r: True)
    ls.on_localized(0.1, [])
    assert ls.frame_due == 0.2 and ls.awaiting == {'a'}


def test_a_gone_localization_is_given_up_with_the_answers_it_would_have_caused():
    ls = team('a', timeout=1.0)
    ls.on_frame(0.1, ('a',), lambda r: True)
    alive = {'a': True, '/overhead_localization': True}
    assert ls.waiting(10.0, alive.get)
    assert ls.waiting(11.5, alive.get)        # alive: a slow localization is waited for
    alive['/overhead_localization'] = False
    assert not ls.waiting(11.6, alive.get)
    assert ls.end_wait() == ([], False) and ls.active == {'a'}


def test_frames_do_nothing_without_lockstep():
    ls = Lockstep(False)
    ls.on_frame(0.1, ('a',), lambda r: True)
    assert not ls.blocked() and ls.frame_due is None
