"""formation_control.health: the pose and driver/status watchdogs behind a heartbeat's health."""
import pytest

from formation_control import health as hm
from formation_control.health import DIAG_ERROR, DIAG_OK, DIAG_STALE, DIAG_WARN, Health

TIMEOUT = 0.5


def test_constants_are_the_messages():
    """The plain ints stand for formation_control/Heartbeat and diagnostic_msgs levels."""
    from diagnostic_msgs.msg import DiagnosticStatus
    assert (hm.OK, hm.NO_POSE, hm.NO_DRIVER, hm.STOPPED) == (0, 1, 2, 3)
    assert (DIAG_OK, DIAG_WARN, DIAG_ERROR, DIAG_STALE) == (
        DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR, DiagnosticStatus.STALE)
    try:
        from formation_control.msg import Heartbeat     # generated: in the devel space only
    except ImportError:
        pytest.skip('formation_control messages not built')
    assert (hm.OK, hm.NO_POSE, hm.NO_DRIVER, hm.STOPPED) == (
        Heartbeat.OK, Heartbeat.NO_POSE, Heartbeat.NO_DRIVER, Heartbeat.STOPPED)


# -- pose watchdog --------------------------------------------------------------------------
def test_ok_while_poses_come():
    h = Health(TIMEOUT)
    assert h.check(10.0) == (hm.OK, 'waiting for the first pose')
    for k in range(20):
        t = 10.0 + 0.05 * k
        h.on_pose(t)
        assert h.check(t + 0.04) == (hm.OK, '')


def test_no_pose_after_the_timeout_since_the_last_pose():
    h = Health(TIMEOUT)
    h.on_pose(10.0)
    assert h.check(10.5)[0] == hm.OK            # not older than the timeout yet
    assert h.check(10.51) == (hm.NO_POSE, 'pose older than 0.50 s')


def test_a_fresh_pose_recovers():
    h = Health(TIMEOUT)
    h.on_pose(10.0)
    assert h.check(11.0)[0] == hm.NO_POSE
    h.on_pose(11.0)
    assert h.check(11.0) == (hm.OK, '')


def test_no_pose_holds_until_a_pose_arrives():
    """Time going back (a new simulation) does not clear NO_POSE: only a pose does."""
    h = Health(TIMEOUT)
    h.on_pose(10.0)
    assert h.check(11.0)[0] == hm.NO_POSE
    assert h.check(10.1)[0] == hm.NO_POSE


def test_the_first_pose_is_due_a_timeout_after_the_start():
    h = Health(TIMEOUT)
    assert h.check(3.0)[0] == hm.OK
    assert h.check(3.5)[0] == hm.OK
    assert h.check(3.6) == (hm.NO_POSE, 'pose older than 0.50 s')


def test_time_zero_is_not_a_start():
    """t = 0 may only mean /clock has not arrived: the start is the first time > 0 (a robot
    started while simulated time is held at 40 s sees t = 0, then 40)."""
    h = Health(TIMEOUT)
    assert h.check(0.0)[0] == hm.OK
    assert h.check(40.0)[0] == hm.OK            # not 40 s without a pose
    assert h.check(40.4)[0] == hm.OK
    assert h.check(40.6)[0] == hm.NO_POSE


def test_time_going_back_before_the_first_pose_restarts_the_count():
    h = Health(TIMEOUT)
    assert h.check(40.0)[0] == hm.OK
    assert h.check(5.0)[0] == hm.OK             # a new simulation: start again at 5
    assert h.check(5.4)[0] == hm.OK
    assert h.check(5.6)[0] == hm.NO_POSE


# -- driver watchdog ------------------------------------------------------------------------
def fed(t=10.0):
    """Health with a pose at t."""
    h = Health(TIMEOUT)
    h.on_pose(t)
    return h


def test_a_driver_never_heard_is_not_required():
    h = fed()
    for k in range(100):
        h.on_pose(10.0 + 0.1 * k)
        assert h.check(10.0 + 0.1 * k)[0] == hm.OK


def test_driver_ok_and_warn_are_fine():
    h = fed()
    h.on_driver_status(10.0, DIAG_OK, 'connected')
    assert h.check(10.1) == (hm.OK, '')
    h.on_driver_status(10.2, DIAG_WARN, 'battery low')
    assert h.check(10.3) == (hm.OK, '')


@pytest.mark.parametrize('level,name', [(DIAG_ERROR, 'ERROR'), (DIAG_STALE, 'STALE')])
def test_driver_error_or_stale_is_no_driver_with_its_message(level, name):
    h = fed()
    h.on_driver_status(10.0, level, 'no reply from 192.168.1.12')
    assert h.check(10.01) == (hm.NO_DRIVER, 'driver %s: no reply from 192.168.1.12' % name)


def test_driver_error_without_a_message():
    h = fed()
    h.on_driver_status(10.0, DIAG_ERROR, '')
    assert h.check(10.01) == (hm.NO_DRIVER, 'driver ERROR')


def test_driver_silent_after_it_was_heard():
    h = fed()
    h.on_driver_status(10.0, DIAG_OK, 'connected')
    h.on_pose(10.5)
    assert h.check(10.5)[0] == hm.OK
    h.on_pose(10.6)
    assert h.check(10.6) == (hm.NO_DRIVER, 'driver/status silent for more than 0.50 s')


def test_driver_recovers():
    h = fed()
    h.on_driver_status(10.0, DIAG_ERROR, 'lost')
    assert h.check(10.1)[0] == hm.NO_DRIVER
    h.on_driver_status(10.2, DIAG_OK, 'connected')
    h.on_pose(10.2)
    assert h.check(10.3) == (hm.OK, '')
    h.on_pose(10.7)
    assert h.check(10.75)[0] == hm.NO_DRIVER      # silent again
    h.on_driver_status(10.8, DIAG_OK, 'connected')
    assert h.check(10.8) == (hm.OK, '')


def test_driver_heard_before_the_clock_counts_from_the_first_time():
    """A status heard at t = 0 (no /clock yet) is not 40 s old when time jumps to 40."""
    h = Health(TIMEOUT)
    h.on_driver_status(0.0, DIAG_OK, 'connected')
    h.on_pose(40.0)
    assert h.check(40.0)[0] == hm.OK
    assert h.check(40.6)[0] == hm.NO_DRIVER


def test_no_driver_is_reported_before_no_pose():
    h = fed()
    h.on_driver_status(10.0, DIAG_ERROR, 'lost')
    assert h.check(11.0) == (hm.NO_DRIVER, 'driver ERROR: lost')
    h.on_driver_status(11.0, DIAG_OK, '')
    assert h.check(11.0) == (hm.NO_POSE, 'pose older than 0.50 s')   # still no pose


def test_driver_silence_uses_the_pose_timeout():
    h = Health(2.0)
    h.on_pose(10.0)
    h.on_driver_status(10.0, DIAG_OK)
    h.on_pose(11.9)
    assert h.check(11.9)[0] == hm.OK
    h.on_pose(12.1)
    assert h.check(12.1) == (hm.NO_DRIVER, 'driver/status silent for more than 2.00 s')


def test_driver_silence_counts_in_wall_time_too_when_a_wall_clock_is_given():
    """Faster than real time a status may be read late in simulated time: silence must also
    hold in wall time before NO_DRIVER (on real robots the two clocks agree)."""
    wall = [100.0]
    h = hm.Health(0.5, wall_clock=lambda: wall[0])
    h.on_pose(10.0)
    h.on_driver_status(10.0, DIAG_OK, 'connected')
    h.on_pose(10.6)
    wall[0] = 100.1                               # 0.6 s simulated, 0.1 s wall
    assert h.check(10.6) == (hm.OK, '')
    wall[0] = 100.6                               # now silent in both
    assert h.check(10.6) == (hm.NO_DRIVER, 'driver/status silent for more than 0.50 s')


def test_while_time_runs_faster_than_real_time_a_late_status_needs_2_s_of_wall_silence():
    """Three team runs on two cores: two controllers read their status 0.5 s late in wall
    time (5 s of simulated time) and reported NO_DRIVER, a false failure. Faster than real time
    the silence must last FAST_WALL_SILENCE wall seconds; at real time the pose timeout."""
    wall = [100.0]
    h = hm.Health(0.5, wall_clock=lambda: wall[0])
    h.on_pose(10.0)
    h.on_driver_status(10.0, DIAG_OK, 'connected')
    h.on_pose(15.0)
    wall[0] = 100.6                               # 5 s simulated, 0.6 s wall: read late
    assert h.check(15.0) == (hm.OK, '')
    h.on_pose(30.0)
    wall[0] = 100.0 + hm.FAST_WALL_SILENCE + 0.01  # 20 s simulated, 2 s wall: silent
    assert h.check(30.0) == (hm.NO_DRIVER, 'driver/status silent for more than 0.50 s')


def test_a_stall_of_simulated_time_does_not_hide_the_pace_of_the_run():
    """S4 in the suite, the other worker busy: the lockstep stalled at t = 259.04 s after the
    leader's kill, so robot2's last status (258.5 s) was 0.54 s old in simulated time and 0.7 s
    in wall time, which looked like real time: NO_DRIVER, and the role manager took its role.
    The run had gone 10x real time: the silence must last FAST_WALL_SILENCE wall seconds."""
    wall = [100.0]
    h = hm.Health(0.5, wall_clock=lambda: wall[0])
    for k in range(2591):                         # 10x real time up to t = 259 s
        t = 0.1 * k
        wall[0] = 100.0 + t / 10.0
        h.on_pose(t)
        if t <= 258.5:
            h.on_driver_status(t, DIAG_OK, 'connected')
        assert h.check(t)[0] == hm.OK
    wall[0] += 0.7                                # stalled: 0.04 s simulated in 0.7 s wall
    h.on_pose(259.04)
    assert h.check(259.04) == (hm.OK, '')
    wall[0] = h.driver.heard_wall + hm.FAST_WALL_SILENCE + 0.01
    assert h.check(259.04) == (hm.NO_DRIVER, 'driver/status silent for more than 0.50 s')
