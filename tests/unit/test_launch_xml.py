"""The bring-up's launch XML: roster machines, one robot.launch include per robot in join order."""
import os
import xml.etree.ElementTree as ET

from formation_control.launch_xml import launch_arg, team_launch_xml
from formation_control.roster import Machine, Roster, RosterRobot

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

ROBOT_LAUNCH = '/home/lab/checkout/launch/robot.launch'
ARGS = {'scenario': '/s/s4.yaml', 'robots': '', 'roster': '/r/roster.yaml', 'formations': '',
        'formation': 'column', 'static_roles': 'false', 'sim': 'hil', 'localization': ''}


def roster():
    robots = [RosterRobot('alpha', 10, '192.168.1.10'),
              RosterRobot('bravo', 11, '192.168.1.11', machine='lab_pc'),
              RosterRobot('charlie', 12, '192.168.1.12', machine='pi'),
              RosterRobot('delta', 13, '192.168.1.13')]
    machines = {'lab_pc': Machine('lab_pc', '127.0.0.1'),
                'pi': Machine('pi', 'pi.local', user='lab', env_loader='/opt/env.sh',
                              ssh_port=2222, timeout=20.5)}
    return Roster(robots=robots, tag_size=0.04, tag_height=0.05, machines=machines,
                  source='/r/roster.yaml')


def parse(xml):
    root = ET.fromstring(xml)
    assert root.tag == 'launch'
    return root


def include_args(inc):
    return {a.get('name'): a.get('value') for a in inc.findall('arg')}


def test_one_include_per_robot_in_join_order():
    root = parse(team_launch_xml(['delta', 'alpha', 'charlie'], None, ROBOT_LAUNCH, ARGS))
    incs = root.findall('include')
    assert [include_args(i)['robot'] for i in incs] == ['delta', 'alpha', 'charlie']
    assert all(i.get('file') == ROBOT_LAUNCH for i in incs)
    assert root.findall('machine') == []                 # no roster: no machines


def test_every_include_carries_the_args_sim_and_localization():
    for inc in parse(team_launch_xml(['a', 'b'], None, ROBOT_LAUNCH, ARGS)).findall('include'):
        got = include_args(inc)
        assert got == dict(ARGS, robot=got['robot'], machine='')
        assert got['sim'] == 'hil' and got['localization'] == ''


def test_machines_from_the_roster():
    root = parse(team_launch_xml(['alpha', 'bravo', 'charlie', 'delta'], roster(), ROBOT_LAUNCH,
                                 ARGS))
    machines = {m.get('name'): m.attrib for m in root.findall('machine')}
    assert machines == {
        # no env loader of its own: the checkout's scripts/env.sh beside launch/
        'lab_pc': {'name': 'lab_pc', 'address': '127.0.0.1', 'ssh-port': '22', 'timeout': '10',
                   'env-loader': '/home/lab/checkout/scripts/env.sh'},
        'pi': {'name': 'pi', 'address': 'pi.local', 'ssh-port': '2222', 'timeout': '20.5',
               'user': 'lab', 'env-loader': '/opt/env.sh'}}
    # machines are declared before the includes that use them
    assert [c.tag for c in root] == ['machine', 'machine'] + ['include'] * 4


def test_robots_placed_on_their_roster_machine():
    root = parse(team_launch_xml(['alpha', 'bravo', 'charlie', 'delta'], roster(), ROBOT_LAUNCH,
                                 ARGS))
    placed = {include_args(i)['robot']: include_args(i)['machine']
              for i in root.findall('include')}
    assert placed == {'alpha': '', 'bravo': 'lab_pc', 'charlie': 'pi', 'delta': ''}


def test_args_are_quoted_safely():
    nasty = 'a "quoted" <path> & \'more\'\nline'
    xml = team_launch_xml(['r0'], None, '/p/with "quote"/robot.launch',
                          dict(ARGS, scenario=nasty, formation='x&y'))
    inc = parse(xml).find('include')
    assert inc.get('file') == '/p/with "quote"/robot.launch'
    got = include_args(inc)
    # quoteattr writes a newline as &#10;, which XML attribute normalisation keeps
    assert got['scenario'] == nasty and got['formation'] == 'x&y'


def test_launch_arg():
    assert [launch_arg(v) for v in (True, False, None, 'hil', '', 3)] == [
        'true', 'false', '', 'hil', '', '3']


def eval_expressions(text):
    """The expressions of every $(eval ...) in ``text`` (parentheses balanced)."""
    out, start = [], text.find('$(eval ')
    while start >= 0:
        i, depth = start + 2, 1
        while depth:
            depth += {'(': 1, ')': -1}.get(text[i], 0)
            i += 1
        out.append(text[start + len('$(eval '):i - 1])
        start = text.find('$(eval ', i)
    return out


def test_every_eval_of_sim_in_the_launch_files_means_what_it_says():
    """roslaunch hands an arg "true" or "false" to $(eval) as a Python bool, so ``sim !=
    'false'`` was true for sim:=false (simulated time and the simulator on real robots) and
    ``sim == 'true'`` false for sim:=true (no driver status from the simulator). Every $(eval)
    of the launch files that reads ``sim`` must give, through roslaunch, what the same
    expression gives on the plain string."""
    from roslaunch.substitution_args import resolve_args
    launch_dir = os.path.join(ROOT, 'launch')
    found = 0
    for name in sorted(os.listdir(launch_dir)):
        with open(os.path.join(launch_dir, name)) as f:
            text = f.read()
        for expr in eval_expressions(text):
            if 'sim' not in expr.replace('sim_time', ''):
                continue
            found += 1
            for sim in ('true', 'hil', 'false'):
                got = resolve_args('$(eval %s)' % expr, context={'arg': {'sim': sim}})
                assert got == str(eval(expr, {}, {'sim': sim})), (name, expr, sim, got)
    assert found >= 8
