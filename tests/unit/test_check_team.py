"""nodes/check_team --driver: the e-puck2 driver's parameters robot.launch loads, or the one
line that stops roslaunch (run as roslaunch runs it: rosrun, a subprocess)."""
import subprocess

import pytest
import yaml


def check_team(*args):
    p = subprocess.run(['rosrun', 'formation_control', 'check_team'] + list(args),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def test_driver_parameters_in_hil():
    rc, out, err = check_team('--scenario', 'e4_leader_failure', '--sim', 'hil',
                              '--robot', 'robot1', '--driver')
    assert (rc, err) == (0, '')
    params = yaml.safe_load(out)
    assert params['port_param'] == '/sim/emulators/robot1'
    assert params == {'epuck2_address': '127.0.0.1', 'port_param': '/sim/emulators/robot1',
                      'wheel_radius': pytest.approx(0.0205, abs=1e-12), 'axle': 0.053,
                      'steps_per_rev': 1000, 'speed_clamp': 1100}


def test_hil_with_a_generic_scenario_stops_with_one_line():
    rc, out, err = check_team('--scenario', 's4_leader_failure', '--sim', 'hil')
    assert rc == 2 and out == ''
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith('team.launch:')
    assert "robot profile is 'generic'" in lines[0] and 'Fix: ' in lines[0]


def test_driver_without_a_robot_stops():
    rc, out, err = check_team('--scenario', 'e4_leader_failure', '--sim', 'hil', '--driver')
    assert rc == 2 and out == ''
    assert err == 'team.launch: --driver: needs --robot and sim hil or false\n'
