"""formation_sim.pacing: the simulator's timetable, pacing and real-time factor."""
import pytest

from formation_sim.pacing import Pacer, Periodic, RealTimeFactor


def due_times(period, dt=0.01, steps=100):
    p = Periodic(period)
    # the simulator's times: steps * dt, not accumulated
    return [round(k * dt, 9) for k in range(1, steps + 1) if p.due(k * dt)]


def test_periodic_is_due_once_per_period_at_the_first_step_at_or_after_it():
    assert len(due_times(1 / 30.0)) == 31                 # instants 0, 1/30, .., 1 s at 100 Hz
    assert due_times(1 / 30.0)[:4] == [0.01, 0.04, 0.07, 0.1]
    assert due_times(0.1)[:3] == [0.01, 0.1, 0.2]         # 0.1 exactly despite rounding
    assert len(due_times(0.01)) == 100                    # every step


def test_periodic_counts_instants_not_calls():
    p = Periodic(0.1)
    assert p.due(0.0) and not p.due(0.05) and not p.due(0.0999)
    assert p.due(0.1 - 1e-12)                             # within rounding of the instant
    assert not p.due(0.15) and p.due(0.2)


def test_pacer_sleeps_to_keep_the_speedup_from_its_anchor():
    p = Pacer(2.0)
    assert p.delay(1.0, 100.0) == 0.0                     # not anchored yet
    p.run(100.0, 3.0)
    p.run(200.0, 9.0)                                     # anchored: no-op
    assert p.delay(4.0, 100.2) == pytest.approx(0.3)      # 1 s simulated = 0.5 s wall
    assert p.delay(4.0, 101.0) == 0.0                     # behind: no sleep
    p.hold()
    p.run(500.0, 4.0)
    assert p.delay(5.0, 500.0) == pytest.approx(0.5)


def test_pacer_without_speedup_never_sleeps():
    p = Pacer(0.0)
    p.run(0.0, 0.0)
    assert p.delay(100.0, 0.0) == 0.0


def test_real_time_factor_over_one_second_windows():
    r = RealTimeFactor()
    assert not r.update(10.0, 0.0) and r.value == 0.0     # the first update starts a window
    assert not r.update(10.9, 1.0)
    assert r.update(11.0, 2.5) and r.value == pytest.approx(2.5)
    assert not r.update(11.5, 3.0)
    assert r.update(13.0, 3.5) and r.value == pytest.approx(0.5)
