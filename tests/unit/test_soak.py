"""Tests of the soak scenario generator (formation_sim.soak)."""
import pytest
import yaml

from formation_control import scenario
from formation_sim.soak import soak_events, soak_scenario

ROBOTS = ['robot0', 'robot1', 'robot2', 'robot3']


def replay(events):
    """The failed set after each event; fails on killing a failed or launching a live robot."""
    failed, sizes = set(), []
    for e in events:
        if 'kill' in e:
            assert e['kill'] not in failed
            failed.add(e['kill'])
        else:
            assert e['launch'] in failed
            failed.discard(e['launch'])
        sizes.append(len(failed))
    return sizes


def test_events_are_seeded_spaced_and_consistent():
    ev = soak_events(ROBOTS, 1800, seed=3)
    assert ev == soak_events(ROBOTS, 1800, seed=3)
    assert ev != soak_events(ROBOTS, 1800, seed=4)
    ts = [e['t'] for e in ev]
    gaps = [b - a for a, b in zip(ts, ts[1:])]
    assert ts[0] == 60.0 and min(gaps) >= 20.0 - 0.01 and max(gaps) <= 60.0 + 0.01
    assert ts[-1] <= 1800 - 120
    sizes = replay(ev)
    assert max(sizes) == 2 and min(sizes) >= 0
    assert {e.get('kill') for e in ev} >= set(ROBOTS), 'every robot fails at least once'
    assert any('launch' in e for e in ev)


def test_max_failed_is_respected_and_checked():
    assert max(replay(soak_events(ROBOTS, 3600, seed=1, max_failed=1))) == 1
    with pytest.raises(ValueError, match='max_failed'):
        soak_events(ROBOTS, 600, seed=1, max_failed=4)


def test_soak_scenario_checks_every_event_on_its_own():
    with open(scenario.resolve('s4_nominal')) as f:
        base = yaml.safe_load(f)
    data = soak_scenario(base, 600, seed=2)
    scn = scenario.parse(data, 'soak.yaml')
    assert scn.duration == 600 and scn.seed == 2 and len(scn.events) >= 6
    reform = [x for x in scn.expect if 'reformed_within' in x]
    assert [x['after'] for x in reform] == [e.t for e in scn.events]
    assert {x['reformed_within'] for x in reform} == {60.0}
    detect = [x['after'] for x in scn.expect if 'detected_within' in x]
    join = [x['after'] for x in scn.expect if 'joined_within' in x]
    assert detect == [e.t for e in scn.events if e.kind == 'kill']
    assert join == [e.t for e in scn.events if e.kind == 'launch']
    assert {x['detected_within'] for x in scn.expect if 'detected_within' in x} == {0.3}
    assert {x['joined_within'] for x in scn.expect if 'joined_within' in x} == {1.0}
    always = [x['always'] for x in scn.expect if 'always' in x]
    assert always == [{'min_distance': pytest.approx(0.23), 'max_contacts': 0}]   # 2 Rr + 2 cm
    assert data['expect'][-1] == {'always': {'min_distance': 'profile', 'max_contacts': 0}}
    assert scn.controller == base.get('controller', {})      # (the base's gains, if any)
