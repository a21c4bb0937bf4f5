"""Sim, hil or real as a launch choice (formation_control.launch_modes): what each runs and
which choices stop the launch with a fix."""
import pytest

from formation_control.launch_modes import LaunchModeError, resolve_modes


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
