"""The team that team.launch runs: a scenario played by a roster's robots or by robot0..N-1,
with a formation by name (``load_team``), and the same from a node's private parameters
(``team_from_params``). Every node of the team builds its view of the team here.
"""
from formation_control.paths import DEFAULT_SCENARIO
from formation_control.roster import load_roster
from formation_control.scenario import ScenarioError, load


def with_robots(scn, names):
    """The scenario played by robots ``names`` (join order) instead of its own: a roster, or
    the ``robots:=N`` quick start. Its events and expectations, written for its own robots,
    are dropped (kill_node events stay)."""
    scn.robots = list(names)
    scn.initial_poses = {r: p for r, p in scn.initial_poses.items() if r in scn.robots}
    scn.events = [e for e in scn.events if e.kind == 'kill_node']
    scn.expect = []
    return scn


def with_robot_count(scn, n):
    """The scenario with robots robot0..robot<n-1> (the ``robots:=N`` quick start)."""
    if n < 1:
        raise ScenarioError('robots:=%d: need at least one robot' % n)
    return with_robots(scn, ['robot%d' % i for i in range(n)])


def load_team(scenario=DEFAULT_SCENARIO, robots=0, roster=None, formations=None, formation=None):
    """What team.launch runs: the scenario, played by the roster's robots (``roster`` file) or
    by robot0..N-1 (``robots`` = N > 0), with ``formation`` from ``formations``.
    Returns (Scenario, roster.Roster or None)."""
    scn = load(scenario or DEFAULT_SCENARIO, formations or None, formation or None)
    team = load_roster(roster) if roster else None
    n = int(robots or 0)
    if team is not None and n > 0:
        raise ScenarioError('robots:=%d and roster:=%s: both name the robots. Fix: give one of '
                            'them' % (n, roster))
    if team is not None:
        scn = with_robots(scn, team.names)
    elif n > 0:
        scn = with_robot_count(scn, n)
    return scn, team


TEAM_PARAMS = ('scenario', 'robots', 'roster', 'formations', 'formation')


def team_from_params(get_param):
    """``load_team`` from a node's private parameters ~scenario, ~robots, ~roster, ~formations,
    ~formation (``get_param`` = rospy.get_param)."""
    return load_team(**{k: get_param('~' + k, None) for k in TEAM_PARAMS})
