"""formation_sim.plots: what the figures draw, read back from matplotlib's artists.

A synthetic S4-like run (no bag): four robots on concentric circles, robot0 killed at t = 259 s
(its controller states stop; robot1..3 move up a role) and launched again at t = 400 s (its
states resume), and 20 s of robot0's ground truth not recorded. Each plot function saves its
figure and closes it; the tests keep the figure (``plt.close`` patched) and look at its lines,
axis limits and bounding boxes.
"""
import math
from types import SimpleNamespace

import matplotlib.text
import numpy as np
import pytest

from formation_control.profiles import get_profile
from formation_control.scenario import Event
from formation_control.trajectories import make_trajectory
from formation_sim import plots
from formation_sim.runlog import Run, States

ROBOTS = ['robot0', 'robot1', 'robot2', 'robot3']
RADII = [4.0, 3.35, 4.35, 5.0]
LAG = [0.0, 0.19, 0.3, 0.4]       # [rad] behind robot0: robot1 ends near (-2.85, 1.85) as in S4
KILL, LAUNCH = 259.0, 400.0
GT_LOST = (300.0, 320.0)          # robot0's ground truth not recorded
EVENTS = [Event(KILL, 'kill', 'robot0'), Event(LAUNCH, 'launch', 'robot0')]
PERIOD = 180.0


@pytest.fixture
def figures(monkeypatch):
    """The figures the plot functions close, kept open for the test, closed after it."""
    kept, close = [], plots.plt.close
    # (close('all') is pyplot's own, when its backend is first set up: on a pytest-xdist
    # worker that may happen inside the first plot)
    monkeypatch.setattr(plots.plt, 'close',
                        lambda fig=None: close(fig) if isinstance(fig, str) else kept.append(fig))
    yield kept
    for fig in kept:
        close(fig)


def timeline():
    t = np.arange(0.0, 480.0 + 1e-9, 0.1)
    angle = 2 * math.pi * t / PERIOD
    x = np.array([r * np.cos(angle - lag) for r, lag in zip(RADII, LAG)])
    y = np.array([r * np.sin(angle - lag) for r, lag in zip(RADII, LAG)])
    stopped = t >= KILL
    x[0, stopped], y[0, stopped] = x[0, ~stopped][-1], y[0, ~stopped][-1]   # killed: stands
    known = np.ones_like(x, dtype=bool)
    known[0, (t > GT_LOST[0]) & (t < GT_LOST[1])] = False
    role = np.array([[0, 1, 2, 3]] * len(t)).T
    role[:, t >= KILL] = np.array([[-1, 0, 1, 2]]).T
    role[0, t >= LAUNCH] = 3
    return SimpleNamespace(robots=list(ROBOTS), n_roles=4, t=t, x=x, y=y, known=known, role=role)


def states(t, v, avoiding=()):
    n = len(t)
    mode = ['avoiding' if any(a <= tt < b for a, b in avoiding) else 'tracking' for tt in t]
    zeros = np.zeros(n)
    return States(t=t, role=np.zeros(n, dtype=int), epoch=np.ones(n, dtype=int), mode=mode,
                  obstacle=[''] * n, ex=0.01 * np.sin(t), ey=0.01 * np.cos(t), eth=zeros,
                  v=v, w=0.02 * np.ones(n))


def run_with_a_killed_robot():
    """robot0's states: v = 0.12 m/s until the kill, nothing until the launch, then 0 m/s."""
    t = np.arange(0.0, 480.0, 1 / 30.0)
    alive = (t < KILL) | (t >= LAUNCH)
    t0 = t[alive]
    run = Run()
    run.states['robot0'] = states(t0, np.where(t0 < KILL, 0.12, 0.0), avoiding=[(100, 110)])
    for r in ROBOTS[1:]:
        run.states[r] = states(t, np.full(len(t), 0.1), avoiding=[(265, 270)])
    return run


def line(ax, label):
    found = [ln for ln in ax.get_lines() if ln.get_label() == label]
    assert found, [ln.get_label() for ln in ax.get_lines()]
    return found[0]


def longest_drawn_step(ln, inside=None):
    """The longest x step between consecutive drawn (finite) points of a line, only steps that
    start in ``inside`` (a, b) when given; NaN between two points breaks the line."""
    x, y = (np.asarray(a, dtype=float) for a in ln.get_data())
    ok = np.isfinite(x) & np.isfinite(y)
    steps = [x[k + 1] - x[k] for k in range(len(x) - 1) if ok[k] and ok[k + 1]
             and (inside is None or inside[0] <= x[k] <= inside[1])]
    return max(steps) if steps else 0.0


def errors_figure(figures, tmp_path, profile=None, run=None):
    run = run or run_with_a_killed_robot()
    if profile is None:
        plots.plot_errors_and_inputs(str(tmp_path / 'e.png'), run, ROBOTS)
    else:
        plots.plot_errors_and_inputs(str(tmp_path / 'e.png'), run, ROBOTS, profile=profile)
    return figures[-1]


def test_a_killed_robots_inputs_and_errors_break_across_its_silence(figures, tmp_path):
    fig = errors_figure(figures, tmp_path)
    v_axis = fig.axes[3]
    ln = line(v_axis, 'robot0')
    # no segment from the last command before the kill to the first after the launch
    assert longest_drawn_step(ln) < 1.0
    x, y = (np.asarray(a, dtype=float) for a in ln.get_data())
    assert np.isnan(y[(x > KILL - 1) & (x < LAUNCH + 1)]).any()
    # the same break in every one of its axes; the other robots' lines are whole
    for ax in fig.axes:
        assert longest_drawn_step(line(ax, 'robot0')) < 1.0
        assert not np.isnan(np.asarray(line(ax, 'robot1').get_ydata(), dtype=float)).any()


def test_a_path_breaks_where_its_ground_truth_was_not_recorded(figures, tmp_path):
    tl = timeline()
    plots.plot_paths(str(tmp_path / 'p.png'), tl, make_trajectory(
        {'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': PERIOD}), [], 0.105, 0.1)
    ax = figures[-1].axes[0]
    x, y = (np.asarray(a, dtype=float) for a in line(ax, 'robot1').get_data())
    assert np.isfinite(x).all()
    x, y = (np.asarray(a, dtype=float) for a in line(ax, 'robot0').get_data())
    lost = ~tl.known[0]
    assert np.isnan(x[lost]).all() and np.isnan(y[lost]).all()
    assert np.isfinite(x[tl.known[0]]).all()


def test_the_v_axis_runs_to_the_profile_limit_not_to_one(figures, tmp_path):
    # without a profile: what was commanded (0.12 m/s here), not the avoiding shading's 1.0
    bottom, top = errors_figure(figures, tmp_path).axes[3].get_ylim()
    assert 0.12 <= top <= 0.15 and -0.02 <= bottom <= 0.0
    epuck = get_profile('epuck2')                  # limit 0.129 m/s (clamp 0.142)
    top = errors_figure(figures, tmp_path, epuck).axes[3].get_ylim()[1]
    assert epuck.max_v <= top <= 1.2 * epuck.max_v
    generic = get_profile('generic')               # 0.30 m/s
    top = errors_figure(figures, tmp_path, generic).axes[3].get_ylim()[1]
    assert generic.max_v <= top <= 1.2 * generic.max_v


def test_the_profile_limit_is_drawn_on_the_v_axis(figures, tmp_path):
    epuck = get_profile('epuck2')
    ax = errors_figure(figures, tmp_path, epuck).axes[3]
    limits = [ln for ln in ax.get_lines() if ln.get_label().startswith('limit')]
    assert limits and set(limits[0].get_ydata()) == {epuck.max_v}


def text_box(text, renderer):
    """A text's extent; an annotation's text alone, without its arrow."""
    if isinstance(text, matplotlib.text.Annotation):
        text.update_positions(renderer)
    return matplotlib.text.Text.get_window_extent(text, renderer)


def boxes_of(fig, texts):
    renderer = fig.canvas.get_renderer()
    return [(t.get_text(), text_box(t, renderer)) for t in texts
            if t.get_visible() and t.get_text().strip()]


def check_legends_hide_nothing(fig):
    """Every legend lies inside the figure and overlaps no axes (their data and labels) and no
    text of the figure outside the legend (annotations, event labels, titles)."""
    renderer = fig.canvas.get_renderer()
    whole = fig.bbox
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert legends
    texts = []
    for ax in fig.axes:
        texts += [t for t in ax.texts] + [ax.title]
    for lg in legends:
        box = lg.get_window_extent(renderer)
        assert box.x0 >= whole.x0 - 1 and box.x1 <= whole.x1 + 1 and box.y0 >= whole.y0 - 1 \
            and box.y1 <= whole.y1 + 1, ('legend cut off', box, whole)
        for ax in fig.axes:
            assert not box.overlaps(ax.get_window_extent(renderer)), (
                'legend over an axes', [t.get_text() for t in lg.get_texts()])
        for text, tbox in boxes_of(fig, texts):
            assert not box.overlaps(tbox), ('legend over the label', text)


def test_no_legend_hides_a_label_or_data(figures, tmp_path):
    tl = timeline()
    traj = make_trajectory({'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': PERIOD})
    plots.plot_paths(str(tmp_path / 'p.png'), tl, traj, [], 0.105, 0.1, EVENTS)
    plots.plot_roles(str(tmp_path / 'r.png'), tl, EVENTS)
    plots.plot_min_distance(str(tmp_path / 'm.png'), tl, np.full(len(tl.t), 0.6), 0.21, EVENTS)
    plots.plot_errors_and_inputs(str(tmp_path / 'e.png'), run_with_a_killed_robot(), ROBOTS)
    assert len(figures) == 4
    for fig in figures:
        check_legends_hide_nothing(fig)


def test_the_paths_labels_overlap_neither_each_other_nor_the_marks(figures, tmp_path):
    tl = timeline()
    traj = make_trajectory({'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': PERIOD})
    plots.plot_paths(str(tmp_path / 'p.png'), tl, traj, [], 0.105, 0.1, EVENTS)
    fig = figures[-1]
    ax = fig.axes[0]
    labels = boxes_of(fig, ax.texts)
    # the failure, the rejoin (same place) and the role changes of robot1..3 at the kill
    assert sorted(t for t, _ in labels) == sorted(
        ['robot0 failed t=259', 'robot0 rejoined t=400', '1>0', '2>1', '3>2'])
    frame = ax.get_window_extent(fig.canvas.get_renderer())
    # the marked points: failure, rejoin, role changes, starts and ends (one-point lines)
    marks = [ln.get_transform().transform(np.column_stack(ln.get_data()).astype(float))[0]
             for ln in ax.get_lines() if len(ln.get_xdata()) == 1]
    assert len(marks) >= 5 + 2 * len(ROBOTS)
    for k, (text, box) in enumerate(labels):
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 \
            and box.y1 <= frame.y1, text
        for other, obox in labels[k + 1:]:
            assert not box.overlaps(obox), (text, other)
        for x, y in marks:
            assert not (box.x0 <= x <= box.x1 and box.y0 <= y <= box.y1), ('label over a mark',
                                                                            text)


def test_the_paths_title_speaks_of_regions_of_influence_only_with_obstacles(figures, tmp_path):
    tl = timeline()
    traj = make_trajectory({'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': PERIOD})
    plots.plot_paths(str(tmp_path / 'a.png'), tl, traj, [], 0.105, 0.1)
    plots.plot_paths(str(tmp_path / 'b.png'), tl, traj, [(0.0, 0.0, 0.3)], 0.105, 0.1)
    without, with_obstacle = (f.axes[0].get_title() for f in figures)
    assert 'influence' not in without and 'dotted' not in without
    assert 'regions of influence' in with_obstacle


def test_break_gaps_inserts_one_nan_per_gap():
    t, a = plots.break_gaps([0.0, 0.1, 0.2, 5.0, 5.1], [1, 2, 3, 4, 5])
    assert list(t[:3]) == [0.0, 0.1, 0.2] and t[3] == pytest.approx(2.6)
    assert np.isnan(a[3]) and list(a[[0, 1, 2, 4, 5]]) == [1, 2, 3, 4, 5]
    t, a = plots.break_gaps([0.0, 0.1, 0.2], [1, 2, 3])
    assert len(t) == 3 and not np.isnan(a).any()


def drawn_points(ax, labels):
    """Display coordinates of the finite points of the lines labelled ``labels``."""
    out = []
    for ln in ax.get_lines():
        if ln.get_label() in labels:
            xy = np.column_stack([np.asarray(a, dtype=float) for a in ln.get_data()])
            xy = xy[np.isfinite(xy).all(axis=1)]
            out.append(ln.get_transform().transform(xy))
    return np.concatenate(out)


def test_event_names_hide_no_data_and_no_other_name(figures, tmp_path):
    """Events close in time (robot2 and robot3 killed 3 and 6 s after robot0) get rows of their
    own; the names sit in a band at the top that no line enters."""
    tl = timeline()
    events = EVENTS + [Event(KILL + 3, 'kill', 'robot2'), Event(KILL + 6, 'kill', 'robot3')]
    plots.plot_roles(str(tmp_path / 'r.png'), tl, events)
    plots.plot_min_distance(str(tmp_path / 'm.png'), tl,
                            np.linspace(0.3, 0.9, len(tl.t)), 0.21, events)
    check_event_names([(figures[0], ROBOTS), (figures[1], ['min distance', '2 Rr (contact)'])])
    plots.plot_errors_and_inputs(str(tmp_path / 'e.png'), run_with_a_killed_robot(), ROBOTS,
                                 events=events)
    check_event_names([(figures[2], ROBOTS)])


def check_event_names(figs):
    """Each figure's event names (in its first axes) overlap no point of the lines labelled
    ``data`` and no other name."""
    for fig, data in figs:
        ax = fig.axes[0]
        names = [(t, b) for t, b in boxes_of(fig, ax.texts)
                 if t.strip().startswith(('kill', 'launch'))]
        assert len(names) == 4, [t for t, _ in names]
        points = drawn_points(ax, data)
        for k, (text, box) in enumerate(names):
            inside = ((points[:, 0] >= box.x0) & (points[:, 0] <= box.x1)
                      & (points[:, 1] >= box.y0) & (points[:, 1] <= box.y1))
            assert not inside.any(), ('the name hides data', text, fig.axes[0].get_title())
            for other, obox in names[k + 1:]:
                assert not box.overlaps(obox), (text, other)
