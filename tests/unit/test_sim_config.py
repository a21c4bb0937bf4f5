"""formation_sim.sim_config: the simulator's options from its parameters and the scenario."""
import math

import pytest
import yaml

from formation_control import scenario as sc
from formation_control.profiles import get_profile
from formation_sim.sim_config import (OptionError, SimConfig, initial_poses, load_scenario,
                                      robot_names)

SCENARIO = {'name': 'x', 'robots': ['a', 'b'], 'formation': 'rhombus', 'profile': 'epuck2',
            'trajectory': {'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': 180},
            'duration': 10, 'localization': 'camera', 'seed': 5,
            'initial_poses': {'b': {'x': 1.0, 'y': 2.0, 'theta_deg': 90}},
            'obstacles': [{'x': 1.0, 'y': 1.0, 'r': 0.2}],
            'sim': {'speedup': 5, 'pose_noise_xy': 0.01, 'physics_rate': 200,
                    'watchdog': False, 'bounds': [-5, -5, 5, 5]}}


def params(**given):
    """A get_param over private parameters ``given`` (rospy.get_param's signature)."""
    table = {'~' + k: v for k, v in given.items()}
    return lambda name, default=None: table.get(name, default)


def config(scn=None, **given):
    return SimConfig.from_params(params(**given), scn)


@pytest.fixture
def scn():
    return sc.parse(dict(SCENARIO))


def test_defaults_without_a_scenario():
    c = config()
    assert c.robots == ['robot0', 'robot1', 'robot2', 'robot3'] and c.profile.name == 'generic'
    assert c.localization == 'ideal' and c.ideal and c.speedup == 1.0
    assert (c.dt, c.clock_period) == (0.01, 0.01)
    assert c.ground_truth_period == c.pose_period == pytest.approx(1 / 30.0)
    assert c.cmd_timeout == 0.5 and c.bounds is None and c.accel_limit is None
    assert (c.pose_noise_xy, c.pose_noise_theta, c.pose_latency, c.pose_dropout) == (0, 0, 0, 0)
    assert (c.seed, c.start_paused, c.wait_for_team, c.sync, c.sync_timeout) == \
        (0, False, 0, False, 1)
    assert c.driver_status is True
    r = get_profile('generic').radius
    assert c.initial_poses == [(4 * r * k, 0.0, 0.0) for k in range(4)]   # a row along x


@pytest.mark.parametrize('value,names', [
    (3, ['robot0', 'robot1', 'robot2']), ('2', ['robot0', 'robot1']),
    ('a b  c', ['a', 'b', 'c']), ('a,b', ['a', 'b']), (['x', 'y'], ['x', 'y']),
    ('', ['robot0', 'robot1', 'robot2', 'robot3'])])      # '' = not given: 4
def test_robots_as_count_names_or_list(value, names):
    assert config(robots=value).robots == names


def test_robot_names_refuses_a_bool():
    with pytest.raises(ValueError):
        robot_names(True)


def test_parameter_over_scenario_over_default(scn):
    c = config(scn)
    assert c.speedup == 5.0 and c.pose_noise_xy == 0.01 and c.dt == 1 / 200.0   # scenario
    assert c.clock_period == 0.01 and c.pose_latency == 0.0                     # default
    assert c.cmd_timeout is None and c.bounds == (-5.0, -5.0, 5.0, 5.0)
    c = config(scn, speedup=2, pose_noise_xy=0.0, clock_period=0.02, watchdog=True)
    assert (c.speedup, c.pose_noise_xy, c.clock_period, c.cmd_timeout) == (2.0, 0.0, 0.02, 0.5)


def test_scenario_gives_robots_profile_poses_obstacles_localization_seed(scn):
    c = config(scn)
    assert c.robots == ['a', 'b'] and c.profile.name == 'epuck2'
    assert c.initial_poses[0] == pytest.approx(scn.initial_pose('a'))
    assert c.initial_poses[1] == pytest.approx((1.0, 2.0, math.pi / 2))
    assert c.obstacles == [(1.0, 1.0, 0.2)]
    assert c.localization == 'camera' and not c.ideal and c.seed == 5
    c = config(scn, profile='generic', seed=9, localization='ideal')
    assert (c.profile.name, c.seed, c.localization) == ('generic', 9, 'ideal')


def test_an_empty_string_counts_as_not_given(scn):
    """Launch files pass '' for "the scenario's value": it never overrides the scenario."""
    c = config(scn, localization='', speedup='', physics_rate=' ', seed='', profile='')
    assert (c.localization, c.speedup, c.dt, c.seed, c.profile.name) == \
        ('camera', 5.0, 1 / 200.0, 5, 'epuck2')
    c = config(localization='', speedup='', clock_period='', sync='', start_paused='')
    assert (c.localization, c.speedup, c.clock_period, c.sync, c.start_paused) == \
        ('ideal', 1.0, 0.01, False, False)


def test_values_as_strings_from_a_launch_file(scn):
    c = config(scn, speedup='0', clock_period='0.05', watchdog='true', sync='true',
               bounds='[0, 0, 3, 3]', accel_limit='1.5', driver_status='false')
    assert (c.speedup, c.clock_period, c.cmd_timeout, c.sync) == (0.0, 0.05, 0.5, True)
    assert c.bounds == (0.0, 0.0, 3.0, 3.0) and c.accel_limit == 1.5 and not c.driver_status
    assert config(scn, bounds='none').bounds is None


def test_initial_poses_from_yaml_or_a_mapping(scn):
    c = config(initial_poses='{robot1: {x: 1, y: -2, theta_deg: 180}}', robots=2)
    assert c.initial_poses == [(0.0, 0.0, 0.0), (1.0, -2.0, math.pi)]
    c = config(scn, initial_poses={'a': {'x': 3, 'y': 4}})    # theta_deg 0 when left out
    assert c.initial_poses[0] == (3.0, 4.0, 0.0)
    assert c.initial_poses[1] == pytest.approx((1.0, 2.0, math.pi / 2))   # the scenario's
    assert config(initial_poses='{}').initial_poses == config().initial_poses
    assert initial_poses(['p', 'q'], '', None, radius=0.5) == [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0)]


@pytest.mark.parametrize('given,words', [
    ({'speedup': 'fast'}, '~speedup'), ({'physics_rate': 0}, '~physics_rate'),
    ({'pose_rate': -1}, '~pose_rate'), ({'localization': 'gps'}, '~localization'),
    ({'sync': 'maybe'}, '~sync'), ({'bounds': [1, 2]}, '~bounds'),
    ({'initial_poses': '{robot0: {y: 1}}'}, '~initial_poses'),
    ({'initial_poses': '[1, 2]'}, '~initial_poses'), ({'initial_poses': '{a: [}'}, 'YAML'),
    ({'profile': 'tank'}, 'tank'), ({'clock_period': -0.01}, '~clock_period'),
    # a negative noise level stopped the simulator mid-run (numpy's normal), a dropout of 1 or
    # more dropped every pose without a word
    ({'speedup': -2}, '~speedup: must be >= 0'), ({'pose_noise_xy': -0.01}, '~pose_noise_xy'),
    ({'pose_noise_theta_deg': float('nan')}, '~pose_noise_theta_deg: must be >= 0'),
    ({'wheel_bias_std': -1}, '~wheel_bias_std'), ({'wheel_factor_std': -1}, '~wheel_factor_std'),
    ({'pose_latency': -0.1}, '~pose_latency'),
    ({'pose_dropout': 1.0}, r'~pose_dropout: a probability per sample in \[0, 1\)'),
    ({'cmd_timeout': 0}, '~cmd_timeout: must be positive')])
def test_bad_values_are_refused_naming_the_parameter(given, words):
    with pytest.raises(ValueError, match=words) as e:
        config(**given)
    (key,) = given
    if key != 'profile':   # (the profiles' own error, which names the file)
        # the option travels with the error: check_scenario names the scenario's sim.<key>
        assert isinstance(e.value, OptionError) and e.value.name == key


def test_load_scenario_only_when_given():
    assert load_scenario(params()) is None
    assert load_scenario(params(scenario='')) is None
    s = load_scenario(params(scenario='s4_nominal', robots=2))    # as team.launch plays it
    assert s.name == 's4_nominal' and s.robots == ['robot0', 'robot1']


def test_make_world_builds_the_configured_physics(scn):
    c = config(scn, accel_limit=2.0)
    w = c.make_world()
    assert w.names == ['a', 'b'] and w.dt == c.dt and w.cmd_timeout is None
    assert w.pose[1].tolist() == pytest.approx([1.0, 2.0, math.pi / 2])
    assert [(o.x, o.y, o.r) for o in w.obstacles] == [(1.0, 1.0, 0.2)]
    assert w.bounds == (-5.0, -5.0, 5.0, 5.0) and w.accel_limit == 2.0


# -- hardware in the loop (~hil) ------------------------------------------------------------
def test_hil_leaves_the_watchdog_and_the_driver_status_to_the_drivers():
    e4 = sc.load('e4_leader_failure')           # profile epuck2
    c = config(e4)
    assert (c.hil, c.cmd_timeout, c.driver_status) == (False, 0.5, True)
    c = config(e4, hil=True)
    assert (c.hil, c.cmd_timeout, c.driver_status) == (True, None, False)
    assert c.profile.name == 'epuck2' and c.robots == ['robot0', 'robot1', 'robot2', 'robot3']
    c = config(e4, hil='true', watchdog=True, driver_status=True)   # as a launch file gives it
    assert (c.hil, c.cmd_timeout, c.driver_status) == (True, None, False)
    assert config(e4, hil='false').hil is False
    assert config(e4, hil='').hil is False      # '' = not given


@pytest.mark.parametrize('scenario, given', [('s4_nominal', {}),
                                             ('e4_leader_failure', {'profile': 'generic'})])
def test_hil_with_a_profile_the_emulators_cannot_speak_is_refused(scenario, given):
    with pytest.raises(ValueError) as e:
        config(sc.load(scenario), hil=True, **given)
    msg = str(e.value)
    assert msg.startswith('~hil: ') and "the robot profile is 'generic'" in msg
    assert 'Fix: profile: epuck2 in the scenario, or sim:=true' in msg


def test_hil_is_a_flag():
    with pytest.raises(ValueError, match='~hil: expected true or false'):
        config(sc.load('e4_leader_failure'), hil='sometimes')


def test_the_runners_clock_period_only_with_the_outputs_in_ideal_localization_in_the_sim():
    from formation_control import scenario as scenario_mod
    from formation_sim.recording import CLOCK_PERIOD, runner_clock_period
    s4 = scenario_mod.load('s4_nominal')
    assert runner_clock_period(s4, 'true', '') == 0.0 == runner_clock_period(s4, 'true', 'ideal')
    assert runner_clock_period(s4, 'true', 'camera') == CLOCK_PERIOD       # polled clocks
    assert runner_clock_period(s4, 'hil', '') == CLOCK_PERIOD
    s4.sim['clock_period'] = 0.05                                           # the scenario's
    assert runner_clock_period(s4, 'true', '') == 0.05


@pytest.mark.parametrize('sim,words', [
    ({'physics_rate': -1}, ['sim.physics_rate', 'must be positive, got -1']),
    ({'speedup': 'fast'}, ['sim.speedup', "expected a number, got 'fast'"]),
    ({'bounds': [1, 2]}, ['sim.bounds', 'expected [xmin, ymin, xmax, ymax]']),
    ({'watchdog': 'maybe'}, ['sim.watchdog', 'expected true or false']),
    ({'pose_dropout': 1.5}, ['sim.pose_dropout', 'a probability per sample in [0, 1), got 1.5']),
])
def test_a_scenarios_bad_sim_value_is_refused_naming_the_file_and_the_key(tmp_path, sim, words):
    """run_scenario checks the sim: section as /sim will read it, before anything starts."""
    p = tmp_path / 'bad_sim.yaml'
    p.write_text(yaml.safe_dump({'name': 'x', 'robots': ['robot0'], 'duration': 10, 'sim': sim,
                                 'trajectory': {'type': 'circle', 'center': [0, 0],
                                                'radius': 4.0, 'period': 180}}))
    with pytest.raises(sc.ScenarioError) as e:
        SimConfig.check_scenario(sc.load(str(p)))
    msg = str(e.value)
    assert msg.startswith(str(p)) and 'Fix:' in msg and 'leave' in msg
    for w in words:
        assert w in msg


def test_a_good_sim_section_passes_the_check():
    cfg = SimConfig.check_scenario(sc.parse(
        {'name': 'x', 'robots': ['robot0'], 'duration': 10, 'sim': {'speedup': 5},
         'trajectory': {'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': 180}}))
    assert cfg.speedup == 5.0


def test_check_scenario_tells_a_bad_parameter_from_a_bad_file_value(tmp_path):
    """check_sim reads team.launch's arguments over the file in one pass: a bad argument is the
    argument's OptionError, a bad value of the file's sim: section names the file and key."""
    p = tmp_path / 'bad_sim.yaml'
    p.write_text(yaml.safe_dump({'name': 'x', 'robots': ['robot0'], 'duration': 10,
                                 'sim': {'physics_rate': -1},
                                 'trajectory': {'type': 'circle', 'center': [0, 0],
                                                'radius': 4.0, 'period': 180}}))
    scn = sc.load(str(p))

    def params(**given):
        return lambda name, default=None: given.get(name.lstrip('~'), default)

    with pytest.raises(OptionError) as e:
        SimConfig.check_scenario(scn, params(speedup='fast'))
    assert e.value.name == 'speedup' and not isinstance(e.value, sc.ScenarioError)
    with pytest.raises(sc.ScenarioError, match='sim.physics_rate: must be positive'):
        SimConfig.check_scenario(scn, params(speedup='2'))
    # the parameter over the file's value: nothing wrong is left
    assert SimConfig.check_scenario(scn, params(physics_rate='50')).dt == pytest.approx(0.02)
