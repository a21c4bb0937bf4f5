"""Plots of a recorded run, like the thesis's Fig. 3.8 - 3.10 and 4.3 - 4.8, a role timeline and the
minimum inter-robot distance (no ROS; matplotlib Agg).

What is drawn is what was recorded: a line breaks wherever its samples stop (a killed robot's
controller state, ground truth the bag lost) instead of joining the last sample before the gap
to the first after it. Each legend sits outside its axes (right), so it hides no data and no
label; the labels of failures, rejoins and role changes are placed where they overlap neither
each other nor the marked points, and the names of the events on the time plots sit in a band
at the top that the data are kept out of. The v axis of the inputs runs to the robots' profile
limit (``profile.max_v``), not to what the shading of the avoiding intervals would stretch it to.
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.text  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402

from formation_sim.metrics import GT_GAP  # noqa: E402

COLOURS = ['tab:orange', 'tab:blue', 'tab:green', 'tab:purple', 'tab:red', 'tab:cyan',
           'tab:brown', 'tab:pink']


EVENT_MARKERS = {'kill': ('X', 'failed'), 'freeze': ('X', 'frozen'), 'launch': ('^', 'rejoined'),
                 'drop_localization': ('v', 'lost pose'), 'cut_link': ('v', 'link cut')}

# every legend: outside its axes, to the right, top-aligned (tight_layout makes room for it)
LEGEND = dict(loc='upper left', bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8)


def _robot_of(event):
    """The robot an event concerns, or None (kill_node)."""
    if isinstance(event.target, dict):
        return event.target.get('robot')
    return event.target if event.kind in EVENT_MARKERS else None


def _index_at(tl, t):
    return min(int(np.searchsorted(tl.t, t)), len(tl.t) - 1)


def role_changes(tl):
    """[(t, robot index, old role, new role)] where a robot's acted-on role changes."""
    out = []
    for i in range(len(tl.robots)):
        r = tl.role[i]
        for j in np.nonzero(np.diff(r))[0] + 1:
            out.append((float(tl.t[j]), i, int(r[j - 1]), int(r[j])))
    return out


def sample_gap(t):
    """[s] the longest step between samples of times ``t`` drawn as one line: GT_GAP, or three
    typical steps of a slower series."""
    d = np.diff(np.asarray(t, dtype=float))
    return max(GT_GAP, 3.0 * float(np.median(d))) if len(d) else GT_GAP


def break_gaps(t, *series, gap=None):
    """``t`` and each series with a NaN sample inserted wherever consecutive times are more than
    ``gap`` apart (default ``sample_gap(t)``): matplotlib draws no line across a NaN."""
    t = np.asarray(t, dtype=float)
    series = [np.asarray(s, dtype=float) for s in series]
    if len(t) < 2:
        return (t,) + tuple(series)
    j = np.nonzero(np.diff(t) > (sample_gap(t) if gap is None else gap))[0] + 1
    if not len(j):
        return (t,) + tuple(series)
    return (np.insert(t, j, 0.5 * (t[j - 1] + t[j])),) + tuple(
        np.insert(s, j, np.nan) for s in series)


def _legend(ax, **kw):
    return ax.legend(**dict(LEGEND, **kw))


def _headroom(ax, fraction):
    """Extend the y axis at its top (as drawn: inverted axes too) so that its current range
    fills ``1 - fraction`` of the height: a band free of data."""
    bottom, top = ax.get_ylim()
    ax.set_ylim(bottom, bottom + (top - bottom) / (1.0 - fraction))


def _mark_events(fig, ax, events, labels=True):
    """A dashed line at each event's time and, with ``labels``, its name in a band at the top of
    the axes that the data are kept out of (``_headroom``), on as many rows as names that
    would overlap need. Call once the layout (tight_layout) and the y limits are final."""
    for e in events:
        ax.axvline(e.t, color='0.4', lw=0.8, ls='--')
    if not labels or not len(events):
        return
    renderer = fig.canvas.get_renderer()
    row = 1.35 * 7 * fig.dpi / 72.0 / ax.get_window_extent(renderer).height   # 7 pt text
    x0, x1 = ax.get_xlim()
    placed, rows = [], 0
    for e in sorted(events, key=lambda e: e.t):
        right = (e.t - x0) > 0.8 * (x1 - x0)     # near the right end: the name on the left
        name = '%s %s' % (e.kind, _robot_of(e) or e.target)
        for k in range(len(events)):
            text = ax.text(e.t, 1.0 - 0.2 * row - k * row, (name + ' ') if right else
                           (' ' + name), va='top', ha='right' if right else 'left', fontsize=7,
                           color='0.3', transform=ax.get_xaxis_transform())
            box = text.get_window_extent(renderer)
            if not _overlaps(box, placed):
                break
            text.remove()
        placed.append(box)
        rows = max(rows, k + 1)
    _headroom(ax, (rows + 0.4) * row)


def _overlaps(box, boxes):
    return any(box.overlaps(b) for b in boxes)


def _text_box(text, renderer):
    """The window extent of a Text or an Annotation's text alone (not its arrow)."""
    if isinstance(text, matplotlib.text.Annotation):
        text.update_positions(renderer)
    return matplotlib.text.Text.get_window_extent(text, renderer)


def _place_labels(fig, ax, labels, marks=()):
    """Annotations for ``labels`` [(text, (x, y) in data, fontsize, arrow)], each at the first of
    its candidate offsets (nearest first, pointing into the axes first) where its text stays
    inside the axes and overlaps no text placed before it, no labelled point and none of
    ``marks`` [(x, y) in data]. Call once the axes' limits and layout are final."""
    renderer = fig.canvas.get_renderer()
    ax.apply_aspect()
    frame = ax.get_window_extent(renderer)
    cx, cy = 0.5 * (frame.x0 + frame.x1), 0.5 * (frame.y0 + frame.y1)
    points = [ax.transData.transform(xy) for _, xy, _, _ in labels]
    pad = 4.0     # [px] around each marked point
    taken = [Bbox([[px - pad, py - pad], [px + pad, py + pad]]) for px, py in
             points + [ax.transData.transform(xy) for xy in marks]]
    placed = []
    for (text, xy, size, arrow), (px, py) in zip(labels, points):
        sx = 1.0 if px <= cx else -1.0          # towards the centre of the axes first
        sy = 1.0 if py <= cy else -1.0
        candidates = [(sx * d * a, sy * d * b) for d in ((12, 24, 40, 60) if arrow else
                                                         (4, 9, 16))
                      for a, b in ((1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (0, 1),
                                   (-1, 0), (0, -1))]
        chosen = fallback = None
        for dx, dy in candidates:
            a = ax.annotate(text, xy, xytext=(dx, dy), textcoords='offset points',
                            fontsize=size, ha='left' if dx > 0 else 'right' if dx < 0 else
                            'center', va='bottom' if dy > 0 else 'top' if dy < 0 else 'center',
                            arrowprops=dict(arrowstyle='->', lw=0.8) if arrow else None)
            box = _text_box(a, renderer)
            if (box.x0 >= frame.x0 and box.x1 <= frame.x1 and box.y0 >= frame.y0
                    and box.y1 <= frame.y1 and not _overlaps(box, taken)):
                chosen = a
                break
            if fallback is None:
                fallback = a          # nowhere free: the first candidate
            else:
                a.remove()
        if chosen is None:
            chosen = fallback
        elif fallback is not None:
            fallback.remove()
        taken.append(_text_box(chosen, renderer))
        placed.append(chosen)
    return placed


def plot_paths(path, tl, trajectory, obstacles, robot_radius, region_margin, events=()):
    """Paths with the reference, obstacles and their regions of influence (Fig. 3.8), and the
    points where robots failed (X), rejoined (triangle) or changed role (circle, Fig. 4.3 -
    4.8). A path breaks where its ground truth was not recorded (``tl.known``)."""
    fig, ax = plt.subplots(figsize=(8.6, 7))
    ref = np.array([trajectory.position(t) for t in tl.t])
    ax.plot(ref[:, 0], ref[:, 1], 'k--', lw=0.8, label='reference')
    ends = []      # start and end points (kept clear of the labels)
    for i, r in enumerate(tl.robots):
        c = COLOURS[i % len(COLOURS)]
        x, y = (np.where(tl.known[i], a[i], np.nan) for a in (tl.x, tl.y))
        ax.plot(x, y, color=c, lw=1.2, label=r)
        seen = np.nonzero(np.isfinite(x) & np.isfinite(y))[0]
        if len(seen):
            ax.plot(x[seen[0]], y[seen[0]], 'o', color=c, ms=4)
            ax.plot(x[seen[-1]], y[seen[-1]], 's', color=c, ms=4)
            ends += [(x[seen[0]], y[seen[0]]), (x[seen[-1]], y[seen[-1]])]
    for (ox, oy, ro) in obstacles:
        ax.add_patch(plt.Circle((ox, oy), ro, color='0.3'))
        ax.add_patch(plt.Circle((ox, oy), ro + robot_radius + region_margin, fill=False,
                                ls=':', color='0.3'))
    labels = []
    for t, i, old, new in role_changes(tl):
        j = _index_at(tl, t)
        if new >= 0 and old >= 0:
            ax.plot(tl.x[i, j], tl.y[i, j], 'o', mfc='none', mec='k', ms=7)
            labels.append(('%d>%d' % (old, new), (tl.x[i, j], tl.y[i, j]), 7, False))
    labelled = set()
    for e in events:
        robot = _robot_of(e)
        if robot not in tl.robots:
            continue
        i, j = tl.robots.index(robot), _index_at(tl, e.t)
        marker, what = EVENT_MARKERS[e.kind]
        ax.plot(tl.x[i, j], tl.y[i, j], marker, color='k', ms=10, mfc=COLOURS[i % len(COLOURS)],
                label=what if what not in labelled else None)
        labelled.add(what)
        labels.append(('%s %s t=%g' % (robot, what, e.t), (tl.x[i, j], tl.y[i, j]), 8, True))
    if any(new >= 0 and old >= 0 for _, _, old, new in role_changes(tl)):
        ax.plot([], [], 'o', mfc='none', mec='k', label='role change (old>new)')
    ax.plot([], [], 'o', color='0.4', ms=4, label='start')
    ax.plot([], [], 's', color='0.4', ms=4, label='end')
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    _legend(ax)
    ax.set_title('Paths' + (' (dotted: regions of influence Ri)' if len(obstacles) else ''))
    fig.tight_layout()
    _place_labels(fig, ax, labels, ends)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _finish_time_plot(fig, ax, path, title, events):
    """The common end of a plot against time: grid, legend outside, title, the events' band,
    the file."""
    ax.grid(alpha=0.3)
    _legend(ax)
    ax.set_title(title)
    fig.tight_layout()
    _mark_events(fig, ax, events)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_roles(path, tl, events=()):
    """Role timeline: the role each robot acted on against time (-1: none, failed or standby)."""
    fig, ax = plt.subplots(figsize=(9, 0.6 * len(tl.robots) + 2.2))
    for i, r in enumerate(tl.robots):
        ax.step(tl.t, tl.role[i] + 0.06 * (i - len(tl.robots) / 2), where='post',
                color=COLOURS[i % len(COLOURS)], lw=1.6, label=r)
    ax.set_yticks(range(-1, tl.n_roles))
    ax.set_yticklabels(['none'] + ['leader'] + ['role %d' % k for k in range(1, tl.n_roles)])
    ax.set_ylim(tl.n_roles - 0.5, -1.5)       # inverted: the leader on top, none above it
    ax.set_xlabel('t [s]')
    _finish_time_plot(fig, ax, path, 'Roles', events)


def plot_min_distance(path, tl, min_dist, two_rr, events=()):
    """Smallest centre distance between any two robots (failed ones included) against time
    (NaN where a robot's ground truth was not recorded: the line breaks there)."""
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(tl.t, min_dist, color='tab:blue', lw=1.0, label='min distance')
    ax.axhline(two_rr, color='tab:red', lw=1.0, label='2 Rr (contact)')
    ax.set_ylim(0, max(2.5 * two_rr, float(np.nanmax(min_dist[np.isfinite(min_dist)]))
                       if np.isfinite(min_dist).any() else 1.0) * 1.05)
    ax.set_xlabel('t [s]')
    ax.set_ylabel('[m]')
    _finish_time_plot(fig, ax, path, 'Minimum inter-robot distance', events)


def v_limits(v_values, profile=None):
    """(bottom, top) [m/s] of the v axis: from the profile's limit (``profile.max_v``) and what
    was commanded, with a margin; without a profile, from what was commanded."""
    v = np.concatenate([np.asarray(a, dtype=float).ravel() for a in v_values] or [[]])
    v = v[np.isfinite(v)]
    lo, hi = (float(v.min()), float(v.max())) if len(v) else (0.0, 0.0)
    top = max(hi, profile.max_v) if profile is not None else hi
    bottom = min(lo, 0.0)
    if top - bottom <= 0:
        top = bottom + 1e-3
    margin = 0.08 * (top - bottom)
    return bottom - (margin if bottom < 0 else 0.5 * margin), top + margin


def plot_errors_and_inputs(path, run, robots, profile=None, events=()):
    """Tracking errors ex, ey, eth and inputs v, w against time (Fig. 3.9 - 3.10), with the
    profile's speed limit on the v axis (``profile``: profiles.RobotProfile, else the axis
    follows the data). Each robot's lines break where its controller states stop (a killed
    controller) and resume; the events are marked."""
    fig, axes = plt.subplots(5, 1, figsize=(9, 9), sharex=True)
    labels = ['ex [m]', 'ey [m]', 'e_theta [rad]', 'v [m/s]', 'w [rad/s]']
    for i, r in enumerate(robots):
        s = run.states[r]
        c = COLOURS[i % len(COLOURS)]
        avoiding = np.array([m == 'avoiding' for m in s.mode], dtype=float)
        t, ex, ey, eth, v, w, avoid = break_gaps(s.t, s.ex, s.ey, s.eth, s.v, s.w, avoiding)
        for ax, a in zip(axes, (ex, ey, eth, v, w)):
            ax.plot(t, a, color=c, lw=0.8, label=r)
        avoid = avoid == 1.0          # (NaN at the breaks: not avoiding)
        if avoid.any():
            axes[3].fill_between(t, 0, 1, where=avoid, color=c, alpha=0.15, lw=0,
                                 transform=axes[3].get_xaxis_transform())
    if profile is not None:
        limit = axes[3].axhline(profile.max_v, color='0.3', lw=0.8, ls=':',
                                label='limit %.3g m/s\n(%s)' % (profile.max_v, profile.name))
        _legend(axes[3], handles=[limit])
    # explicit: fill_between's 0..1 (axes fraction) would otherwise stretch the axis to 1 m/s
    axes[3].set_ylim(*v_limits([run.states[r].v for r in robots], profile))
    for ax, lab in zip(axes, labels):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    _legend(axes[0])
    axes[-1].set_xlabel('t [s] (shaded: avoiding)')
    fig.tight_layout()
    for k, ax in enumerate(axes):
        _mark_events(fig, ax, events, labels=k == 0)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_all(out_dir, run, tl, trajectory, obstacles, robot_radius, region_margin, events=(),
             min_dist=None, profile=None):
    """Every plot of a run into out_dir; returns the file paths. ``profile``
    (profiles.RobotProfile): the v axis of errors_inputs.png runs to its speed limit."""
    names = ['paths.png', 'errors_inputs.png', 'roles.png']
    paths = [os.path.join(out_dir, n) for n in names]
    plot_paths(paths[0], tl, trajectory, obstacles, robot_radius, region_margin, events)
    plot_errors_and_inputs(paths[1], run, tl.robots, profile, events)
    plot_roles(paths[2], tl, events)
    if min_dist is not None and len(tl.robots) > 1:
        paths.append(os.path.join(out_dir, 'min_distance.png'))
        plot_min_distance(paths[-1], tl, min_dist, 2.0 * robot_radius, events)
    return paths
