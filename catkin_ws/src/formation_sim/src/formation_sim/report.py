"""The report of a recorded run (no ROS): metrics, the scenario's checks, role changes, detection
latencies, re-formation times; written as report.json beside the run's plots.

``make_report`` works on a loaded ``runlog.Run``; ``analyse`` reads the bag (the rosbag API reads
it offline, no master needed) and writes report.json and the plots.
"""
import json
import os
from dataclasses import dataclass

import numpy as np

from formation_control.formation_controller import FormationController
from formation_control.profiles import get_profile
from formation_control.roles import role_conflict
from formation_sim import metrics, plots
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


def analyse_run(run, scn):
    """The metrics of ``run`` (a runlog.Run) recorded from scenario ``scn``."""
    tl = metrics.Timeline(run, scn.robots, scn.n_roles, metrics.down_intervals(scn.events))
    traj = scn.make_trajectory()
    profile = get_profile(scn.profile)
    return Analysis(
        run=run, scn=scn, tl=tl, traj=traj, profile=profile,
        slot_err=metrics.slot_errors(tl, scn.slots), lead_err=metrics.leader_errors(tl, traj),
        track_err=metrics.robot_tracking_errors(tl, traj, scn.slots),
        min_dist=metrics.min_distances(tl),
        clearance=metrics.obstacle_clearance(tl, scn.obstacles, profile.radius))


def min_robot_distance(a, sim_min_distance=None):
    """The run's smallest distance between two robots' centres [m] (inf with one robot).

    The simulator's own minimum over every physics step (SimStats.min_robot_distance), when
    given, is exact and immune to messages rosbag lost; the recording's is taken with it."""
    if len(a.scn.robots) < 2:
        return float('inf')
    d = float(np.min(a.min_dist))
    if sim_min_distance is not None:
        d = min(d, sim_min_distance)
    return d


def checks(a, min_distance):
    """(ok, text) for every ``expect`` entry, then the role-conflict check, and the conflicts.

    Two robots acting on one role in one epoch must never happen, so that is checked in every
    run (INTERFACE.md)."""
    results = metrics.evaluate(a.scn.expect, a.tl, a.slot_err, a.track_err, min_distance,
                               a.clearance, len(a.run.contacts))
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


def event_figures(a):
    """({event: re-formation time [s]}, {kill: detection latency [s]}) of the scenario's events
    (None where it never re-formed or was never detected)."""
    reform, detection = {}, {}
    for e in a.scn.events:
        if e.kind == 'kill':
            detection['kill %s at %g' % (e.target, e.t)] = metrics.detection_latency(
                a.run, e.target, e.t)
        if e.kind in ('kill', 'launch', 'freeze'):
            reform['%s %s at %g' % (e.kind, e.target, e.t)] = metrics.reformation_time(
                a.tl, a.slot_err, e.t)
    return reform, detection


def _nanmax(a):
    return float(np.nanmax(a)) if np.isfinite(a).any() else None


def report_of(a, wall, sim_min_distance=None):
    """The report dict of an analysed run (JSON-ready: NaN as None).

    ``wall``: the run's wall-clock time [s]; ``sim_min_distance``: the simulator's last
    SimStats.min_robot_distance [m], or None."""
    scn = a.scn
    steady_from = float(min(STEADY_FROM, 0.5 * scn.duration))
    steady = a.tl.window(after=steady_from)
    min_d = min_robot_distance(a, sim_min_distance)
    results, conflicts = checks(a, min_d)
    reform, detection = event_figures(a)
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
        'min_obstacle_clearance_m': float(np.min(a.clearance)) if scn.obstacles else None,
        'contacts': len(a.run.contacts),
        'contact_list': [{'t': c[0], 'kind': c[1], 'a': c[2], 'b': c[3], 'distance_m': c[4]}
                         for c in a.run.contacts],
        'role_changes': role_changes(a.tl),
        'role_conflicts': [c._asdict() for c in conflicts],
        'reformation_time_s': reform,
        'detection_latency_s': detection,
        'checks': [{'ok': bool(ok), 'check': text} for ok, text in results],
        'passed': all(ok for ok, _ in results),
    }
    return json.loads(json.dumps(report, default=float).replace('NaN', 'null'))


def make_report(run, scn, wall, sim_min_distance=None):
    """The report dict of ``run`` (a runlog.Run) recorded from scenario ``scn``."""
    return report_of(analyse_run(run, scn), wall, sim_min_distance)


def write_plots(out, a):
    """The run's plots into folder ``out``; returns their paths."""
    # the avoidance region's margin, drawn around the obstacles
    margin = FormationController(a.profile, a.traj, a.scn.slots, a.scn.controller).avoider.delta
    return plots.plot_all(out, a.run, a.tl, a.traj, a.scn.obstacles, a.profile.radius, margin,
                          a.scn.events, a.min_dist)


def analyse(scn, bag, out, wall, sim_min_distance=None):
    """Report and plots of the run recorded in ``bag`` from scenario ``scn``: writes
    out/report.json and out/*.png; returns (report, plot paths)."""
    a = analyse_run(load_run(bag, scn.robots), scn)
    report = report_of(a, wall, sim_min_distance)
    with open(os.path.join(out, 'report.json'), 'w') as f:
        json.dump(report, f, indent=2)
    return report, write_plots(out, a)
