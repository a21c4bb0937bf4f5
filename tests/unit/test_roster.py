"""Roster and formations files, and the team team.launch runs (team.load_team)."""
import os

import pytest
import yaml

from formation_control import scenario, team
from formation_control.roster import RosterError, load_roster, parse_roster

DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'data')
GOOD = {'robots': [{'name': 'a', 'tag_id': 1, 'address': '10.0.0.1'},
                   {'name': 'b', 'tag_id': 2, 'address': 'epuck-b.local', 'port': 1001,
                    'machine': 'pc'}],
        'tag_size': 0.04, 'tag_height': 0.05,
        'machines': [{'name': 'pc', 'address': '10.0.0.9', 'user': 'lab'}]}


def bad(**change):
    d = yaml.safe_load(yaml.safe_dump(GOOD))
    for path, value in change.items():
        keys = path.split('__')
        node = d
        for k in keys[:-1]:
            node = node[int(k)] if k.isdigit() else node[k]
        if value is KeyError:
            del node[keys[-1]]
        else:
            node[int(keys[-1]) if keys[-1].isdigit() else keys[-1]] = value
    return d


def test_good_roster():
    r = parse_roster(GOOD, 'r.yaml')
    assert r.names == ['a', 'b'] and r.robots[0].port == 1000 and r.robots[1].port == 1001
    assert r.robots[1].machine == 'pc' and r.machines['pc'].user == 'lab'
    assert r.robots[0].heading_offset_deg == 0.0 and r.tag_size == 0.04


@pytest.mark.parametrize('change,key,words', [
    ({'robots__0__colour': 'red'}, 'robots[0].colour', 'unknown key'),
    ({'robots__0__tag_id': KeyError}, 'robots[0]', "missing field 'tag_id'"),
    ({'robots__1__name': 'a'}, 'robots[1].name', "duplicate robot 'a'"),
    ({'robots__1__tag_id': 1}, 'robots[1].tag_id', 'tag 1 is also'),
    ({'robots__1__tag_id': 587}, 'robots[1].tag_id', 'integer 0..586'),
    ({'robots__1__machine': 'pi'}, 'robots[1].machine', "unknown machine 'pi'"),
    ({'robots__0__address': '10.0.0.300'}, 'robots[0].address', 'not an IPv4'),
    ({'robots__0__port': 0}, 'robots[0].port', 'integer 1..65535'),
    ({'robots__0__name': 'robot/0'}, 'robots[0].name', 'bad robot name'),
    ({'tag_size': KeyError}, 'tag_size', 'missing field'),
    ({'tag_size': -1}, 'tag_size', 'expected a number > 0'),
    ({'machines__0__address': KeyError}, 'machines[0]', "missing field 'address'"),
    ({'robots': []}, 'robots', 'non-empty list'),
])
def test_bad_roster_names_file_key_and_fix(change, key, words):
    with pytest.raises(RosterError) as e:
        parse_roster(bad(**change), 'lab.yaml')
    msg = str(e.value)
    assert msg.startswith('lab.yaml: %s: ' % key), msg
    assert words in msg and 'Fix: ' in msg


def test_roster_file_errors(tmp_path):
    with pytest.raises(RosterError, match='cannot read the roster'):
        load_roster(str(tmp_path / 'missing.yaml'))
    p = tmp_path / 'broken.yaml'
    p.write_text('robots: [\n')
    with pytest.raises(RosterError, match='not valid YAML'):
        load_roster(str(p))


def test_load_team_with_roster_formations_and_robot_count():
    scn, roster = team.load_team('s4_nominal', roster=os.path.join(DATA, 'roster_six.yaml'),
                                     formations=os.path.join(DATA, 'formations_hex.yaml'),
                                     formation='column')
    assert scn.robots == ['alpha', 'bravo', 'charlie', 'delta', 'echo', 'foxtrot']
    assert scn.n_roles == 6 and [round(s.l, 2) for s in scn.slots] == [0.6, 1.2, 1.8, 2.4, 3.0]
    assert roster.machines['lab_pc'].address == '127.0.0.1'
    scn, roster = team.load_team('s4_nominal', robots=16)
    assert roster is None and len(scn.robots) == 16 and scn.n_roles == 4
    with pytest.raises(scenario.ScenarioError, match='both name the robots'):
        team.load_team('s4_nominal', robots=3, roster=os.path.join(DATA, 'roster_six.yaml'))


def test_bad_formations_file_names_the_file_and_formation(tmp_path):
    f = tmp_path / 'formations.yaml'
    f.write_text('tight:\n  slots:\n    - {l: 0.1, phi_deg: 180}\n'
                 'typo:\n  slots:\n    - {l: 1.0, phi: 180}\n'
                 'empty: {}\n')
    with pytest.raises(scenario.ScenarioError) as e:
        team.load_team('s4_nominal', formations=str(f), formation='tight')
    assert str(e.value).startswith('%s: tight.slots: roles 0 and 1 are 0.100 m apart' % f)
    with pytest.raises(scenario.ScenarioError) as e:
        team.load_team('s4_nominal', formations=str(f), formation='typo')
    assert str(e.value).startswith('%s: typo.slots[0].phi: unknown key' % f)
    with pytest.raises(scenario.ScenarioError, match='empty: missing field slots'):
        team.load_team('s4_nominal', formations=str(f), formation='empty')
    with pytest.raises(scenario.ScenarioError, match="unknown formation 'nope'"):
        team.load_team('s4_nominal', formations=str(f), formation='nope')
