"""Sim, hil or real as a launch choice (formation_control.launch_modes): what each runs and
which choices stop the launch with a fix."""
import pytest
import yaml

from formation_control.launch_modes import (LaunchModeError, Modes, driver_params,
                                            localization_mode, resolve_modes)
from formation_control.profiles import get_profile
from formation_control.roster import load_roster


def everything(_package):
    return True


def nothing(_package):
    return False


def test_the_default_runs_the_simulator_with_the_scenarios_localization():
    m = resolve_modes('true', '', 'ideal', installed=nothing)
    assert (m.sim, m.localization, m.simulated, m.drivers) == ('true', 'ideal', True, False)


def test_an_empty_localization_argument_never_overrides_the_scenario():
    assert resolve_modes('true', '', 'camera', installed=everything).localization == 'camera'
    assert resolve_modes('true', 'ideal', 'camera', installed=everything).localization == 'ideal'


def test_the_localization_is_the_arguments_else_the_scenarios_else_ideal():
    """One resolution for the launch, the runner, the controllers and the runner's clock."""
    assert localization_mode('camera', 'ideal') == 'camera'
    assert localization_mode('', 'camera') == 'camera'
    assert localization_mode('', '') == localization_mode('', None) == 'ideal'


def test_hil_simulates_through_drivers_and_real_robots_run_on_wall_time():
    hil = resolve_modes('hil', 'ideal', 'ideal', installed=everything)
    assert hil.simulated and hil.drivers
    real = resolve_modes('False', 'camera', 'ideal', installed=everything)
    assert (real.sim, real.simulated, real.drivers) == ('false', False, True)


@pytest.mark.parametrize('sim, loc, scn_loc, words', [
    ('hil', '', 'ideal', 'sim:=hil runs every robot through its e-puck2 driver'),
    ('false', 'camera', 'ideal', 'sim:=false runs every robot through its e-puck2 driver'),
    ('true', 'camera', 'ideal', 'localization:=camera: needs the overhead AprilTag'),
    ('true', '', 'camera', 's.yaml: localization: camera: needs the overhead AprilTag'),
])
def test_a_mode_whose_package_is_missing_stops_with_the_fix(sim, loc, scn_loc, words):
    with pytest.raises(LaunchModeError) as e:
        resolve_modes(sim, loc, scn_loc, 's.yaml', installed=nothing)
    assert words in str(e.value) and 'Fix: ' in str(e.value)


@pytest.mark.parametrize('sim, loc, words', [
    ('real', 'ideal', 'sim:=real: unknown. Fix: use one of true|hil|false'),
    ('true', 'gps', 'localization:=gps: unknown. Fix: use ideal or camera'),
    ('false', 'ideal', 'Fix: localization:=camera'),
])
def test_unknown_or_impossible_choices_are_refused(sim, loc, words):
    with pytest.raises(LaunchModeError) as e:
        resolve_modes(sim, loc, 'ideal', installed=everything)
    assert words in str(e.value)


# -- the e-puck2 driver's parameters (driver_params) ----------------------------------------
EPUCK2 = get_profile('epuck2')
GEOMETRY = dict(wheel_radius=0.0205, axle=0.053, steps_per_rev=1000, speed_clamp=1100)


@pytest.fixture
def roster(tmp_path):
    path = tmp_path / 'lab.yaml'
    path.write_text(yaml.safe_dump({
        'robots': [{'name': 'robot0', 'tag_id': 0, 'address': '192.168.1.10', 'port': 1001}],
        'tag_size': 0.04, 'tag_height': 0.05}))
    return load_roster(str(path))


def test_hil_drives_the_simulators_emulator_with_the_profiles_geometry():
    params = driver_params(Modes('hil', 'ideal'), 'robot3', EPUCK2)
    assert params == dict(GEOMETRY, epuck2_address='127.0.0.1',
                          port_param='/sim/emulators/robot3')
    assert params['wheel_radius'] == pytest.approx(0.0205, abs=1e-12)
    assert isinstance(params['steps_per_rev'], int) and isinstance(params['speed_clamp'], int)


def test_real_robots_take_the_rosters_address_and_port(roster):
    params = driver_params(Modes('false', 'camera'), 'robot0', EPUCK2, roster)
    assert params == dict(GEOMETRY, epuck2_address='192.168.1.10', port=1001)
    assert 'port_param' not in params


def test_real_robots_without_a_roster_are_refused_with_the_fix():
    with pytest.raises(LaunchModeError) as e:
        driver_params(Modes('false', 'camera'), 'robot0', EPUCK2)
    msg = str(e.value)
    assert 'sim:=false drives the real robots' in msg and 'none given' in msg
    assert 'Fix: give roster:=FILE with {name: robot0, tag_id, address, port}' in msg


def test_a_robot_missing_from_the_roster_is_refused_with_the_fix(roster):
    with pytest.raises(LaunchModeError) as e:
        driver_params(Modes('false', 'camera'), 'robot1', EPUCK2, roster, source='lab.yaml')
    msg = str(e.value)
    assert 'lab.yaml has no robot robot1' in msg and 'Fix: ' in msg


@pytest.mark.parametrize('sim', ['hil', 'false'])
def test_a_profile_without_steppers_cannot_be_driven(roster, sim):
    with pytest.raises(LaunchModeError) as e:
        driver_params(Modes(sim, 'camera'), 'robot0', get_profile('generic'), roster)
    msg = str(e.value)
    assert "sim:=%s runs e-puck2 drivers, but the robot profile is 'generic'" % sim in msg
    assert 'Fix: profile: epuck2 in the scenario, or sim:=true' in msg
