"""Plots of a recorded run, like the thesis's Fig. 3.8 - 3.10 (no ROS; matplotlib Agg)."""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = ['tab:orange', 'tab:blue', 'tab:green', 'tab:purple', 'tab:red', 'tab:cyan',
           'tab:brown', 'tab:pink']


def plot_paths(path, tl, trajectory, obstacles, robot_radius, region_margin, events=()):
    """Paths with the reference, obstacles and their regions of influence (Fig. 3.8)."""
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
    for t, text in events:
        j = min(np.searchsorted(tl.t, t), len(tl.t) - 1)
        for i in range(len(tl.robots)):
            if tl.role[i, j] == 0:
                ax.annotate(text, (tl.x[i, j], tl.y[i, j]), fontsize=8,
                            arrowprops=dict(arrowstyle='->'), xytext=(10, 10),
                            textcoords='offset points')
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.legend(loc='best', fontsize=8)
    ax.set_title('Paths (dotted: regions of influence Ri)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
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


def plot_all(out_dir, run, tl, trajectory, obstacles, robot_radius, region_margin, events=()):
    paths = [os.path.join(out_dir, 'paths.png'), os.path.join(out_dir, 'errors_inputs.png')]
    plot_paths(paths[0], tl, trajectory, obstacles, robot_radius, region_margin, events)
    plot_errors_and_inputs(paths[1], run, tl.robots)
    return paths
