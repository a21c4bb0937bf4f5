"""Plots of a recorded run, like the thesis's Fig. 3.8 - 3.10 and 4.3 - 4.8, a role timeline and the
minimum inter-robot distance (no ROS; matplotlib Agg)."""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = ['tab:orange', 'tab:blue', 'tab:green', 'tab:purple', 'tab:red', 'tab:cyan',
           'tab:brown', 'tab:pink']


EVENT_MARKERS = {'kill': ('X', 'failed'), 'freeze': ('X', 'frozen'), 'launch': ('^', 'rejoined'),
                 'drop_localization': ('v', 'lost pose')}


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


def _mark_events(ax, events):
    for e in events:
        ax.axvline(e.t, color='0.4', lw=0.8, ls='--')
        ax.text(e.t, 1.0, ' %s %s' % (e.kind, _robot_of(e) or e.target), rotation=90,
                va='top', ha='right', fontsize=7, color='0.3',
                transform=ax.get_xaxis_transform())


def plot_paths(path, tl, trajectory, obstacles, robot_radius, region_margin, events=()):
    """Paths with the reference, obstacles and their regions of influence (Fig. 3.8), and the
    points where robots failed (X), rejoined (triangle) or changed role (dot, Fig. 4.3 - 4.8)."""
    fig, ax = plt.subplots(figsize=(7, 7))
    ref = np.array([trajectory.position(t) for t in tl.t])
    ax.plot(ref[:, 0], ref[:, 1], 'k--', lw=0.8, label='reference')
    for i, r in enumerate(tl.robots):
        c = COLOURS[i % len(COLOURS)]
        ax.plot(tl.x[i], tl.y[i], color=c, lw=1.2, label=r)
        ax.plot(tl.x[i, 0], tl.y[i, 0], 'o', color=c, ms=4)
        ax.plot(tl.x[i, -1], tl.y[i, -1], 's', color=c, ms=4)
    for (ox, oy, ro) in obstacles:
        ax.add_patch(plt.Circle((ox, oy), ro, color='0.3'))
        ax.add_patch(plt.Circle((ox, oy), ro + robot_radius + region_margin, fill=False,
                                ls=':', color='0.3'))
    for t, i, old, new in role_changes(tl):
        j = _index_at(tl, t)
        if new >= 0 and old >= 0:
            ax.plot(tl.x[i, j], tl.y[i, j], 'o', mfc='none', mec='k', ms=7)
            ax.annotate('%d>%d' % (old, new), (tl.x[i, j], tl.y[i, j]), fontsize=7,
                        xytext=(4, -10), textcoords='offset points')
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
        ax.annotate('%s %s t=%g' % (robot, what, e.t), (tl.x[i, j], tl.y[i, j]), fontsize=8,
                    arrowprops=dict(arrowstyle='->'), textcoords='offset points',
                    xytext=(12, 12) if e.kind != 'launch' else (12, -22))
    ax.plot([], [], 'o', mfc='none', mec='k', label='role change (old>new)')
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.legend(loc='best', fontsize=8)
    ax.set_title('Paths (dotted: regions of influence Ri)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_roles(path, tl, events=()):
    """Role timeline: the role each robot acted on against time (-1: none, failed or standby)."""
    fig, ax = plt.subplots(figsize=(8, 0.6 * len(tl.robots) + 2.2))
    for i, r in enumerate(tl.robots):
        ax.step(tl.t, tl.role[i] + 0.06 * (i - len(tl.robots) / 2), where='post',
                color=COLOURS[i % len(COLOURS)], lw=1.6, label=r)
    _mark_events(ax, events)
    ax.set_yticks(range(-1, tl.n_roles))
    ax.set_yticklabels(['none'] + ['leader'] + ['role %d' % k for k in range(1, tl.n_roles)])
    ax.invert_yaxis()
    ax.set_xlabel('t [s]')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=min(4, len(tl.robots)), loc='lower right')
    ax.set_title('Roles')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_min_distance(path, tl, min_dist, two_rr, events=()):
    """Smallest centre distance between any two robots (failed ones included) against time."""
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(tl.t, min_dist, color='tab:blue', lw=1.0, label='min distance')
    ax.axhline(two_rr, color='tab:red', lw=1.0, label='2 Rr (contact)')
    _mark_events(ax, events)
    ax.set_ylim(0, max(2.5 * two_rr, float(np.nanmax(min_dist[np.isfinite(min_dist)]))
                       if np.isfinite(min_dist).any() else 1.0) * 1.05)
    ax.set_xlabel('t [s]')
    ax.set_ylabel('[m]')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title('Minimum inter-robot distance')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_errors_and_inputs(path, run, robots):
    """Tracking errors ex, ey, eth and inputs v, w against time (Fig. 3.9 - 3.10)."""
    fig, axes = plt.subplots(5, 1, figsize=(8, 9), sharex=True)
    labels = ['ex [m]', 'ey [m]', 'e_theta [rad]', 'v [m/s]', 'w [rad/s]']
    for i, r in enumerate(robots):
        s = run.states[r]
        c = COLOURS[i % len(COLOURS)]
        for ax, a in zip(axes, (s.ex, s.ey, s.eth, s.v, s.w)):
            ax.plot(s.t, a, color=c, lw=0.8, label=r)
        avoiding = np.array([m == 'avoiding' for m in s.mode])
        if avoiding.any():
            axes[3].fill_between(s.t, 0, 1, where=avoiding, color=c, alpha=0.15,
                                 transform=axes[3].get_xaxis_transform())
    for ax, lab in zip(axes, labels):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, ncol=4)
    axes[-1].set_xlabel('t [s] (shaded: avoiding)')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_all(out_dir, run, tl, trajectory, obstacles, robot_radius, region_margin, events=(),
             min_dist=None):
    """Every plot of a run into out_dir; returns the file paths."""
    names = ['paths.png', 'errors_inputs.png', 'roles.png']
    paths = [os.path.join(out_dir, n) for n in names]
    plot_paths(paths[0], tl, trajectory, obstacles, robot_radius, region_margin, events)
    plot_errors_and_inputs(paths[1], run, tl.robots)
    plot_roles(paths[2], tl, events)
    if min_dist is not None and len(tl.robots) > 1:
        paths.append(os.path.join(out_dir, 'min_distance.png'))
        plot_min_distance(paths[-1], tl, min_dist, 2.0 * robot_radius, events)
    return paths
