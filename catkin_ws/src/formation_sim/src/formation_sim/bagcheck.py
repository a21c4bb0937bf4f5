"""check_bag: a recorded run of the team, simulated or real, checked and summarised (no ROS).

``make check-bag BAG=run.bag [SCENARIO=file]`` (nodes/check_bag). The bag is read through
``bagio`` and analysed by the runner's own modules (``runlog``, ``metrics``, ``report``,
``plots``), so the figures and plots are those of ``run_scenario``:

* formation and tracking errors (slot error of the followers, the leader's distance to the
  reference; RMS and max in steady state), the scenario's ``expect`` checks and the role-
  conflict check;
* the minimum distance between robots (the simulator's own, ``/sim/stats``, where recorded);
* role changes (the role tables) and, for every robot a table dropped, the detection latency
  (its last heartbeat to that table, ``metrics.detection_latency``);
* gaps in localization: per robot, the ``pose`` stamps further apart than the bound across
  which the report interpolates (``metrics.gap_bound``).

Positions come from ``ground_truth`` (simulator); a bag without it (real robots) is measured
on the localization's ``pose`` instead, which the summary says. The scenario comes from the
bag's ``/run/scenario`` (run_scenario records it) or from ``--scenario``.

Bad input raises ``bagio.BagError`` naming the problem and the fix.
"""
import json
import os
from dataclasses import dataclass

import numpy as np
import yaml

from formation_control import scenario as scenario_mod
from formation_sim import metrics, report as report_mod
from formation_sim.bagio import Bag, BagError, read_messages
from formation_sim.runlog import run_of
from formation_sim.recording import SCENARIO_TOPIC, TEAM_TOPICS

MAX_GAPS_LISTED = 5     # the longest gaps of each robot named in the summary


@dataclass
class Checked:
    report: dict            # report.json's fields, plus the check_bag ones
    plots: list             # paths of the plots written
    lines: list             # the summary, as printed


def team_topics_present(present, robots):
    """The robots of ``robots`` with a ``pose`` or ``ground_truth`` topic in ``present``."""
    return [r for r in robots if '/%s/pose' % r in present or '/%s/ground_truth' % r in present]


def load_scenario(path, present, scenario=None):
    """The scenario: the file ``scenario`` if given, else the bag's /run/scenario."""
    if scenario:
        try:
            return scenario_mod.load(scenario)
        except scenario_mod.ScenarioError as e:
            raise BagError('--scenario: %s' % e) from e
    if SCENARIO_TOPIC not in present:
        raise BagError('%s: the bag does not say which scenario the team ran (no %s: only '
                       'run_scenario records it). Fix: give it, make check-bag BAG=%s '
                       'SCENARIO=<the scenario file or name given to team.launch>'
                       % (path, SCENARIO_TOPIC, path))
    text = next(m.data for _, m, _ in read_messages(path, lambda t: t == SCENARIO_TOPIC))
    try:
        return scenario_mod.parse(yaml.safe_load(text), source='%s:%s' % (path, SCENARIO_TOPIC))
    except scenario_mod.ScenarioError as e:
        raise BagError('%s: its %s is not a valid scenario (%s). Fix: give the scenario file, '
                       'SCENARIO=...' % (path, SCENARIO_TOPIC, e)) from e


def localization_gaps(track, bound=None):
    """Gaps in one robot's poses: [(start [s], length [s])] where consecutive stamps are further
    apart than ``bound`` (default ``metrics.gap_bound`` of the median period), longest first."""
    t = track.t
    if len(t) < 2:
        return []
    dt = np.diff(t)
    b = metrics.gap_bound(float(np.median(dt))) if bound is None else bound
    k = np.flatnonzero(dt > b)
    return sorted(((float(t[i]), float(dt[i])) for i in k), key=lambda g: -g[1])


def check(path, scenario=None, out=None):
    """Check the bag at ``path``: writes out/check_bag.json and the plots when ``out`` is
    given; returns ``Checked``."""
    with Bag(path) as bag:      # its index read once for the topics and the run
        present = bag.topics()
        missing = [t for t in TEAM_TOPICS if t not in present]
        scn = load_scenario(path, present, scenario)
        robots = team_topics_present(present, scn.robots)
        if missing or not robots:
            raise BagError(
                '%s: not a recorded run of the team: it has no %s (it holds %s). Fix: record the '
                'team\'s topics: rosbag record %s and, per robot, pose, ground_truth (simulator), '
                'mobile_base/cmd_vel and controller/state (README "Recorded runs"), or use '
                'run_scenario --bag-topics minimal' % (
                    path, ', '.join(missing + ([] if robots else ['/<robot>/pose for any of %s'
                                                                  % ' '.join(scn.robots)])),
                    ', '.join(sorted(present)) or 'no topic', ' '.join(TEAM_TOPICS)))
        absent = [r for r in scn.robots if r not in robots]
        if absent:
            raise BagError('%s: no pose nor ground_truth of %s, robots of scenario %s. Fix: give '
                           'the scenario the team ran (SCENARIO=...), or record every robot\'s pose'
                           % (path, ' '.join(absent), scn.name))
        run = run_of(bag, scn.robots)
    has_gt = all(len(run.ground_truth[r].t) > 1 for r in scn.robots)
    if not has_gt:
        run.ground_truth = dict(run.poses)
    lines = ['check_bag %s: scenario %s, robots %s' % (path, scn.name, ' '.join(scn.robots)),
             'positions from %s' % ('ground_truth (simulator)' if has_gt else
                                    "the localization's pose topics: the bag has no "
                                    'ground_truth (real robots); errors are as localized')]
    a = report_mod.analyse_run(run, scn)
    rep = report_mod.report_of(a, float('nan'))
    for k in ('wall_time_s', 'real_time_factor'):
        rep.pop(k, None)        # (not in a bag)
    rep['bag'] = path
    rep['positions_from'] = 'ground_truth' if has_gt else 'pose'
    rep['detection_latency_s'] = detections(run)
    gaps = {r: localization_gaps(run.poses[r]) for r in scn.robots}
    rep['localization_gaps'] = {
        r: {'count': len(g), 'longest_s': g[0][1] if g else 0.0,
            'missing_s': float(sum(x[1] for x in g)),
            'longest': [{'t': x[0], 'length_s': x[1]} for x in g[:MAX_GAPS_LISTED]]}
        for r, g in gaps.items()}
    lines += summary_lines(rep)
    plots = []
    if out:
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, 'check_bag.json'), 'w') as f:
            json.dump(rep, f, indent=2)
        plots = report_mod.write_plots(out, a)
        lines.append('wrote %s and %s' % (os.path.join(out, 'check_bag.json'), ' '.join(plots)))
    return Checked(rep, plots, lines)


def detections(run):
    """{'<robot> dropped at <t>': detection latency [s]} for every robot a role table dropped
    (in the previous table, in neither the slots nor the standby of this one)."""
    out = {}
    tables = metrics.role_tables(run)
    for prev, cur in zip(tables[:-1], tables[1:]):
        gone = (set(prev[2]) | set(prev[3])) - set(cur[2]) - set(cur[3]) - {''}
        for robot in sorted(gone):
            out['%s dropped at %.3f' % (robot, cur[0])] = metrics.detection_latency(
                run, robot, cur[0])
    return out


def _fmt(v, unit, scale=1.0, digits=4):
    return 'n/a' if v is None else '%.*g %s' % (digits, v * scale, unit)


def summary_lines(rep):
    """The summary of a check_bag report, one line per figure."""
    lines = [
        'leader tracking error (after %g s): RMS %s, max %s' % (
            rep['steady_state_from_s'], _fmt(rep['leader_tracking_error_rms_m'], 'm'),
            _fmt(rep['leader_tracking_error_max_m'], 'm')),
        'slot error (after %g s): RMS %s, max %s' % (
            rep['steady_state_from_s'], _fmt(rep['slot_error_rms_m'], 'm'),
            _fmt(rep['slot_error_max_m'], 'm')),
        'min distance between robots: %s; contacts %s' % (
            _fmt(rep['min_inter_robot_distance_m'], 'm'), rep['contacts']),
        'role changes: %d' % len(rep['role_changes'])]
    lines += ['  t = %8.3f s: %s' % (c['t'], ' '.join(r or '-' for r in c['roles']))
              for c in rep['role_changes']]
    lines += ['detection latency, %s: %s' % (k, _fmt(v, 's', digits=3))
              for k, v in rep['detection_latency_s'].items()] or ['no robot dropped']
    for r, g in rep['localization_gaps'].items():
        lines.append('localization gaps of %s: %d%s' % (r, g['count'], '' if not g['count'] else
                     ', longest %.3f s at t = %.3f s, %.3f s missing in all' % (
                         g['longest_s'], g['longest'][0]['t'], g['missing_s'])))
    lines += report_mod.figure_lines(rep)
    lines += ['[%s] %s' % ('ok' if c['ok'] else 'FAIL', c['check']) for c in rep['checks']]
    lines.append('check_bag: %s' % ('every check holds' if rep['passed'] else 'a check FAILED'))
    return lines
