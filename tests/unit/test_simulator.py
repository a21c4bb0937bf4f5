"""formation_sim.simulator: the simulator's loop without ROS (fake wall clock)."""
import math

import pytest

from formation_sim.sim_config import SimConfig
from formation_sim.simulator import DRIVER_STATUS_PERIOD, HELD_STATUS_PERIOD, Simulator


def make(wall=0.0, **given):
    table = {'~' + k: v for k, v in given.items()}
    return Simulator(SimConfig.from_params(lambda n, d=None: table.get(n, d)), wall)


def run(sim, seconds, wall=0.0):
    """Ticks of ``seconds`` of simulated time (the physics rate's steps)."""
    return [sim.step(wall) for _ in range(int(round(seconds / sim.cfg.dt)))]


def test_outputs_at_their_periods_of_simulated_time():
    sim = make(robots=2)
    ticks = run(sim, 1.0)
    assert ticks[-1].t == pytest.approx(1.0) and not any(t.held for t in ticks)
    assert sum(t.ground_truth for t in ticks) == 31          # 30 Hz: instants 0 .. 1 s
    assert sum(t.driver_status for t in ticks) == int(round(1 / DRIVER_STATUS_PERIOD)) + 1
    assert all(t.clock for t in ticks)                       # clock_period = dt
    assert sum(len(t.poses) for t in ticks) == 2 * 31        # ideal: every robot at 30 Hz
    assert ticks[0].poses[1].robot == 'robot1' and ticks[0].poses[1].stamp == ticks[0].t


def test_clock_period_0_sends_clock_only_with_the_outputs():
    sim = make(robots=2, clock_period=0)
    ticks = run(sim, 1.0)
    outputs = [t for t in ticks if t.ground_truth or t.driver_status or t.poses or t.contacts]
    assert [t.t for t in ticks if t.clock] == [t.t for t in outputs]
    assert 30 <= len(outputs) <= 34 < len(ticks)          # the 30 Hz poses, not every step
    camera_free = run(make(robots=1, clock_period=0, localization='none', driver_status=False),
                      0.5)
    assert [t.ground_truth for t in camera_free] == [t.clock for t in camera_free]


def test_no_poses_unless_ideal_and_no_status_when_drivers_publish_it():
    ticks = run(make(localization='none', driver_status=False), 0.5)
    assert not any(t.poses or t.driver_status for t in ticks)
    assert sum(t.ground_truth for t in ticks) == 16


def test_pause_at_holds_time_at_that_instant():
    sim = make(robots=1)
    sim.set_pause_at(0.5)
    ticks = run(sim, 1.0)
    held = [t for t in ticks if t.held]
    assert held[0].paused_at and held[0].stats and held[0].t == pytest.approx(0.5)
    assert not any(t.paused_at for t in held[1:])
    assert {t.t for t in held} == {held[0].t} and sim.world.t == pytest.approx(0.5)
    sim.set_paused(False)
    assert not sim.step(0.0).held


def test_while_held_clock_repeats_and_the_driver_status_goes_on_in_wall_time():
    sim = make(robots=1, start_paused=True)
    walls = [0.02 * k for k in range(1, 101)]                # 2 s of the held loop's passes
    ticks = [sim.step(w) for w in walls]
    assert all(t.held and t.clock and t.t == 0.0 for t in ticks)
    at = [0.0] + [w for w, t in zip(walls, ticks) if t.driver_status]
    gaps = [b - a for a, b in zip(at, at[1:])]
    assert len(gaps) >= 9 and all(HELD_STATUS_PERIOD - 1e-9 <= g < HELD_STATUS_PERIOD + 0.021
                                  for g in gaps)


def test_wait_for_team_starts_time_when_every_robot_is_up():
    sim = make(robots=2, wait_for_team=60)
    assert sim.step(1.0).held
    sim.team_beat('robot1')
    assert sim.step(2.0).held
    sim.team_beat('robot0')
    tick = sim.step(3.0)
    assert not tick.held and tick.team_missing == [] and tick.stats
    assert sim.step(3.0).team_missing is None


def test_wait_for_team_gives_up_at_its_wall_deadline():
    sim = make(wall=100.0, robots=3, wait_for_team=10)
    sim.team_beat('robot1')
    assert sim.step(110.0).held
    tick = sim.step(110.5)
    assert not tick.held and tick.team_missing == ['robot0', 'robot2']


def test_start_paused_is_not_a_team_wait():
    sim = make(robots=1, start_paused=True, wait_for_team=60)
    assert sim.team_wait is None and sim.step(0.0).held


class FakeWall:
    def __init__(self, on_sleep=None):
        self.now, self.on_sleep = 0.0, on_sleep

    def sleep(self, dt):
        self.now += dt
        if self.on_sleep:
            self.on_sleep(self.now)


def test_lockstep_waits_for_the_answer_then_for_no_silent_robot():
    sim = make(robots=2, sync=True, sync_timeout=1.0)
    sim.command('robot0', 0.0, 0.0)
    sim.command('robot1', 0.0, 0.0)
    tick = sim.step(0.0)
    assert len(tick.poses) == 2 and sim.blocked()
    # robot0 answers after 0.1 s wall, robot1 never
    wall = FakeWall(lambda now: now >= 0.1 and sim.command('robot0', 0.1, 0.0))
    assert sim.wait_for_answers(lambda: wall.now, wall.sleep, lambda: False) == (['robot1'], False)
    assert wall.now == pytest.approx(1.0, abs=1e-3)          # held for the timeout
    run(sim, 0.04)
    assert sim.blocked() and sim.lockstep.awaiting == {'robot0'}
    wall = FakeWall(lambda now: sim.command('robot0', 0.1, 0.0))
    assert sim.wait_for_answers(lambda: wall.now, wall.sleep, lambda: False) == ([], False)
    assert wall.now < 0.01


def test_a_lockstep_wait_returns_at_until_still_owed_and_goes_on_at_the_next_call():
    sim = make(robots=1, sync=True, sync_timeout=1.0)
    sim.command('robot0', 0.0, 0.0)
    sim.step(0.0)
    wall = FakeWall()
    assert sim.wait_for_answers(lambda: wall.now, wall.sleep, until=0.2) is None
    assert wall.now == pytest.approx(0.2, abs=1e-3) and sim.lockstep.awaiting == {'robot0'}
    wall.on_sleep = lambda now: now >= 0.3 and sim.command('robot0', 0.1, 0.0)
    assert sim.wait_for_answers(lambda: wall.now, wall.sleep, until=0.4) == ([], False)
    assert not sim.blocked()


def test_lockstep_wait_ends_on_stop():
    sim = make(robots=1, sync=True)
    sim.command('robot0', 0.0, 0.0)
    sim.step(0.0)
    wall = FakeWall()
    sim.wait_for_answers(lambda: wall.now, wall.sleep, lambda: True)
    assert wall.now == 0.0


def test_commands_move_the_robots_and_refused_ones_say_why():
    sim = make(robots=1)
    assert sim.command('robot0', 0.2, 0.0) is None
    run(sim, 0.5)
    assert sim.world.pose[0, 0] == pytest.approx(0.1)
    assert 'non-finite' in sim.command('robot0', math.nan, 0.0)


def test_faults_freeze_and_drop_localization():
    sim = make(robots=2)
    assert sim.unknown('robot9') == "unknown robot 'robot9'; known: robot0 robot1"
    assert sim.unknown('robot1') is None
    sim.freeze('robot0', True)
    sim.command('robot0', 0.2, 0.0)
    run(sim, 0.2)
    assert sim.world.pose[0, 0] == 0.0
    assert sim.drop_localization('robot1', True, 0.5) == pytest.approx(0.7)
    seen = {s.robot for t in run(sim, 0.4) for s in t.poses}
    assert seen == {'robot0'}
    assert sim.drop_localization('robot1', False, 0.0) == -math.inf
    assert 'robot1' in {s.robot for t in run(sim, 0.1) for s in t.poses}
