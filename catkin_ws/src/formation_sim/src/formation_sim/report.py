"""The report of a recorded run (no ROS): metrics, the scenario's checks, role changes, detection
latencies, join and re-formation times, each robot's switches per minute (chattering) and the
longest reverse drive far from a desired posture; written as report.json beside the run's plots.

``make_report`` works on a loaded ``runlog.Run``; ``analyse`` reads the bag (``runlog.load_run``:
the rosbags library, no ROS, no master) and writes report.json and the plots. Beside the bag, the runner
may give what it received itself (``Live``): the simulator's last SimStats (its minimum distance
over every physics step and its contact counts, exact where the bag may have lost messages) and
the killed robots' last heartbeats.

Every run is checked, beyond its ``expect`` entries, for role conflicts (two robots acting on
one role in one epoch) and, with two robots or more and no ``min_distance`` of its own, for the
profile's distance bound (``profiles.RobotProfile.min_distance``).
"""
import json
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

from formation_control.formation_controller import FormationController
from formation_control.profiles import get_profile
from formation_control.roles import role_conflict
from formation_sim import metrics
from formation_sim.runlog import load_run

STEADY_FROM = 60.0     # [s] steady state starts here, or at half the run if that is sooner


@dataclass
class Analysis:
    """One run's arrays on the Timeline grid, from which its report and plots are made."""
    run: object            # runlog.Run
    scn: object            # scenario.Scenario
    tl: metrics.Timeline
    traj: object           # the scenario's reference trajectory
    profile: object        # the robots' profiles.Profile
    slot_err: np.ndarray   # (k, n) [m], NaN when not a follower
    lead_err: np.ndarray   # (n,) [m], NaN without leader
    track_err: np.ndarray  # (k, n) [m]
    min_dist: np.ndarray   # (n,) [m] smallest centre distance between two robots
    clearance: np.ndarray  # (n,) [m] smallest obstacle clearance d - Ro - Rr


@dataclass
class Live:
    """What the runner received during the run, beside the bag (all optional).

    ``min_robot_distance`` [m], ``contacts`` (robot and obstacle contacts and bounds exits):
    from the simulator's last SimStats; ``heard``: robot -> stamps [s] of the last heartbeat
    the runner had from it when it was killed."""
    min_robot_distance: Optional[float] = None
    contacts: Optional[int] = None
    heard: Dict[str, List[float]] = field(default_factory=dict)


def analyse_run(run, scn):
    """The metrics of ``run`` (a runlog.Run) recorded from scenario ``scn``."""
    tl = metrics.Timeline(run, scn.robots, scn.n_roles)
    traj = scn.make_trajectory()
    profile = get_profile(scn.profile)
    return Analysis(
        run=run, scn=scn, tl=tl, traj=traj, profile=profile,
        slot_err=metrics.slot_errors(tl, scn.slots), lead_err=metrics.leader_errors(tl, traj),
        track_err=metrics.robot_tracking_errors(tl, traj, scn.slots),
        min_dist=metrics.min_distances(tl),
        clearance=metrics.obstacle_clearance(tl, scn.obstacles, profile.radius))


def min_robot_distance(a, live=None):
    """The run's smallest distance between two robots' centres [m] (inf with one robot).

    The simulator's own minimum over every physics step (SimStats.min_robot_distance: the
    runner's last, else the bag's last), is exact and immune to messages rosbag lost; the
    recording's is taken with it."""
    if len(a.scn.robots) < 2:
        return float('inf')
    d = [float(np.nanmin(a.min_dist))] if np.isfinite(a.min_dist).any() else []
    if live is not None and live.min_robot_distance is not None:
        d.append(float(live.min_robot_distance))
    if a.run.sim_stats:
        d.append(float(a.run.sim_stats[-1][4]))
    return min(d) if d else float('nan')


def contact_count(a, live=None):
    """Contacts of the run: the simulator's own counts (robot and obstacle contacts, bounds
    exits; the runner's last SimStats, else the bag's last), or the recorded /sim/contacts
    messages if they are more."""
    n = [len(a.run.contacts)]
    if live is not None and live.contacts is not None:
        n.append(int(live.contacts))
    if a.run.sim_stats:
        n.append(int(sum(a.run.sim_stats[-1][1:4])))
    return max(n)


def default_checks(scn, profile):
    """The ``always`` entries every run gets when its file gives none: the profile's distance
    bound with two robots or more."""
    if len(scn.robots) > 1 and not any('min_distance' in (x.get('always') or {})
                                       for x in scn.expect):
        return [{'always': {'min_distance': profile.min_distance}}]
    return []


def checks(a, min_distance, n_contacts=None, live=None):
    """(ok, text) for every ``expect`` entry, the default checks (``default_checks``), then the
    role-conflict check; and the conflicts.

    Two robots acting on one role in one epoch must never happen, so that is checked in every
    run (INTERFACE.md)."""
    expect = list(a.scn.expect) + default_checks(a.scn, a.profile)
    results = metrics.evaluate(
        expect, a.tl, a.slot_err, a.track_err, min_distance, a.clearance,
        contact_count(a, live) if n_contacts is None else n_contacts, run=a.run,
        events=a.scn.events, heard=live.heard if live is not None else None, profile=a.profile)
    conflicts = role_conflict((r, role, epoch) for _, r, role, epoch, _ in a.run.heartbeats)
    results.append((not conflicts, 'role conflicts %d%s' % (
        len(conflicts), ': %s' % conflicts[:3] if conflicts else '')))
    return results, conflicts


def role_changes(tl):
    """[{'t', 'roles'}] each time the role table the robots acted on changes, looked at on
    every 3rd instant of the Timeline grid."""
    out, prev = [], None
    for t in tl.t[::3]:
        cur = tl.roles_at(t)
        if cur != prev:
            out.append({'t': round(float(t), 3), 'roles': cur})
            prev = cur
    return out


def event_figures(a, live=None):
    """({event: re-formation time [s]}, {kill: detection latency [s]}, {launch: join time [s]})
    of the scenario's events (None where it never re-formed, was never detected, never joined)."""
    reform, detection, join = {}, {}, {}
    heard = live.heard if live is not None else {}
    for e in a.scn.events:
        if e.kind == 'kill':
            detection['kill %s at %g' % (e.target, e.t)] = metrics.detection_latency(
                a.run, e.target, e.t, heard.get(e.target, ()))
        if e.kind == 'launch':
            join['launch %s at %g' % (e.target, e.t)] = metrics.join_time(a.run, e.target, e.t)
        if e.kind in ('kill', 'launch', 'freeze'):
            reform['%s %s at %g' % (e.kind, e.target, e.t)] = metrics.reformation_time(
                a.tl, a.slot_err, e.t)
    return reform, detection, join


def _rounded(x, digits=4):
    return None if x is None or not np.isfinite(x) else round(float(x), digits)


def switch_figures(a):
    """{robot: its switches over the run (metrics.switches)}: counts and rates per minute of
    its time with a role (None without such time)."""
    out = {}
    threshold = metrics.flip_threshold(a.profile)
    for r in a.scn.robots:
        sw = metrics.switches(a.run.states.get(r), threshold)
        mode, w_sign = sw.rates()
        out[r] = {'avoid_track_per_min': _rounded(mode), 'w_sign_per_min': _rounded(w_sign),
                  'avoid_track': sw.mode, 'w_sign': sw.w_sign,
                  'with_role_min': round(sw.minutes, 4)}
    return out


def reverse_figure(a):
    """The run's longest reverse drive further than the profile's reverse_distance from the
    desired posture (metrics.longest_reverse): its length, robot and start."""
    d = a.profile.reverse_distance
    rev = metrics.longest_reverse(a.tl, metrics.forward_speeds(a.tl, a.run), a.track_err, d)
    return {'longest_s': round(rev.length, 4), 'robot': rev.robot,
            'from_s': None if rev.t is None else round(rev.t, 3), 'distance_m': d,
            'recorded': round(rev.recorded, 4)}


def figure_lines(rep):
    """The switches and reverse figures of a report as lines, for the runner and check_bag."""
    sw = rep['switches']
    rev = rep['reverse_far']
    return [
        'switches per minute with a role (avoiding<->tracking / w sign): ' + ', '.join(
            '%s %s' % (r, '-' if f['avoid_track_per_min'] is None else '%.2f / %.2f' % (
                f['avoid_track_per_min'], f['w_sign_per_min'])) for r, f in sw.items()),
        'longest reverse drive further than %g m from the desired posture: %s' % (
            rev['distance_m'], 'none' if rev['robot'] is None else '%.2f s (%s from t = %.2f s)'
            % (rev['longest_s'], rev['robot'], rev['from_s']))]


def _nanmax(a):
    return float(np.nanmax(a)) if np.isfinite(a).any() else None


def report_of(a, wall, live=None):
    """The report dict of an analysed run (JSON-ready: NaN as None).

    ``wall``: the run's wall-clock time [s]; ``live``: what the runner received itself
    (``Live``), or None."""
    scn = a.scn
    steady_from = float(min(STEADY_FROM, 0.5 * scn.duration))
    steady = a.tl.window(after=steady_from)
    min_d = min_robot_distance(a, live)
    n_contacts = contact_count(a, live)
    results, conflicts = checks(a, min_d, n_contacts, live)
    reform, detection, join = event_figures(a, live)
    report = {
        'scenario': scn.name, 'source': scn.source,
        'duration_s': scn.duration, 'wall_time_s': round(wall, 2),
        'real_time_factor': round(scn.duration / wall, 2),
        'leader_tracking_error_rms_m': metrics.rms(a.lead_err[steady]),
        'leader_tracking_error_max_m': _nanmax(a.lead_err[steady]),
        'slot_error_rms_m': metrics.rms(a.slot_err[:, steady]),
        'slot_error_max_m': _nanmax(a.slot_err[:, steady]),
        'steady_state_from_s': steady_from,
        'min_inter_robot_distance_m': min_d if len(scn.robots) > 1 else None,
        'min_obstacle_clearance_m': (float(np.nanmin(a.clearance))
                                     if scn.obstacles and np.isfinite(a.clearance).any()
                                     else None),
        'ground_truth_recorded': round(a.tl.recorded(a.tl.window()), 4),
        'contacts': n_contacts,
        'contact_list': [{'t': c[0], 'kind': c[1], 'a': c[2], 'b': c[3], 'distance_m': c[4]}
                         for c in a.run.contacts],
        'role_changes': role_changes(a.tl),
        'role_conflicts': [c._asdict() for c in conflicts],
        'reformation_time_s': reform,
        'detection_latency_s': detection,
        'join_time_s': join,
        'switches': switch_figures(a),
        'reverse_far': reverse_figure(a),
        'checks': [{'ok': bool(ok), 'check': text} for ok, text in results],
        'passed': all(ok for ok, _ in results),
    }
    return json.loads(json.dumps(report, default=float).replace('NaN', 'null'))


def make_report(run, scn, wall, live=None):
    """The report dict of ``run`` (a runlog.Run) recorded from scenario ``scn``."""
    return report_of(analyse_run(run, scn), wall, live)


def write_plots(out, a):
    """The run's plots into folder ``out``; returns their paths. (matplotlib is imported here,
    not with this module: a run without plots, and the runner's own start, do without it.)"""
    from formation_sim import plots
    # the avoidance region's margin, drawn around the obstacles
    margin = FormationController(a.profile, a.traj, a.scn.slots, a.scn.controller).avoider.delta
    return plots.plot_all(out, a.run, a.tl, a.traj, a.scn.obstacles, a.profile.radius, margin,
                          a.scn.events, a.min_dist)


def analyse(scn, bag, out, wall, live=None, plots=True):
    """Report and plots of the run recorded in ``bag`` from scenario ``scn``: writes
    out/report.json and, with ``plots``, out/*.png; returns (report, plot paths). ``live``:
    ``Live`` or None."""
    a = analyse_run(load_run(bag, scn.robots, poses=False), scn)
    report = report_of(a, wall, live)
    with open(os.path.join(out, 'report.json'), 'w') as f:
        json.dump(report, f, indent=2)
    return report, write_plots(out, a) if plots else []
