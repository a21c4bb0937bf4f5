"""Desired posture (thesis eq. 3.6 - 3.11, curvature sign corrected) and the leader filter."""
import math

import numpy as np
import pytest

from formation_control.angles import wrap_angle
from formation_control.posture import (LeaderState, LeaderStateFilter, desired_posture,
                                       slot_position)
from formation_control.trajectories import Circle, Lemniscate

S4_CIRCLE = Circle((0.0, 0.0), 4.0, 180.0)
S4_SLOTS = [(1.0, 135.0), (1.0, 195.0), (1.0, 255.0)]


def leader_on(traj, t):
    r = traj.sample(t)
    return LeaderState(r.x, r.y, r.theta, r.v, r.w, r.v_dot, r.w_dot)


def _d(f, h):
    """Fourth-order central difference (axis 0), 2 samples lost per side."""
    return (f[:-4] - 8 * f[1:-3] + 8 * f[3:-1] - f[4:]) / (12 * h)


def fd_slot(traj, t, l, phi, h):
    """Heading, v, w, v_dot of the slot point traced by a leader on traj, by differences."""
    pts = []
    for k in range(-4, 5):
        r = traj.sample(t + k * h)
        pts.append(slot_position(r.pose, l, phi))
    d1 = _d(np.array(pts), h)                                      # t-2h .. t+2h
    heading = np.unwrap(np.arctan2(d1[:, 1], d1[:, 0]))
    speed = np.hypot(d1[:, 0], d1[:, 1])
    return heading[2], speed[2], _d(heading, h)[0], _d(speed, h)[0]


def test_slot_geometry():
    leader = LeaderState(1.0, -2.0, math.radians(30), 0.1, 0.02)
    for l, phi_deg in S4_SLOTS + [(0.7, 210.0), (0.212, 225.0)]:
        phi = math.radians(phi_deg)
        ref = desired_posture(leader, l, phi)
        dx, dy = ref.x - leader.x, ref.y - leader.y
        assert math.hypot(dx, dy) == pytest.approx(l, abs=1e-12)
        bearing = wrap_angle(math.atan2(dy, dx) - leader.theta)
        assert bearing == pytest.approx(wrap_angle(phi), abs=1e-12)
    # phi = 180 deg: straight behind the leader
    ref = desired_posture(LeaderState(0.0, 0.0, math.pi / 2, 0.1, 0.0), 0.6, math.pi)
    assert (ref.x, ref.y) == pytest.approx((0.0, -0.6), abs=1e-12)


@pytest.mark.parametrize('l, phi_deg', S4_SLOTS)
def test_s4_slots_match_finite_differences(l, phi_deg):
    phi, h = math.radians(phi_deg), 0.1
    for t in np.linspace(0.0, 180.0, 25):
        ref = desired_posture(leader_on(S4_CIRCLE, t), l, phi)
        heading, speed, w, v_dot = fd_slot(S4_CIRCLE, t, l, phi, h)
        assert abs(wrap_angle(ref.theta - heading)) < 1e-9
        assert ref.v == pytest.approx(speed, abs=1e-9)
        assert ref.w == pytest.approx(w, abs=1e-9)
        assert ref.v_dot == pytest.approx(v_dot, abs=1e-9)
        assert ref.w_dot == pytest.approx(0.0, abs=1e-12)     # rigid rotation


@pytest.mark.parametrize('l, phi_deg', S4_SLOTS + [(0.5, 90.0), (0.8, -60.0)])
def test_lemniscate_leader_exact_wd(l, phi_deg):
    """A leader with varying v and w: wd and vd' need vl' and wl' (exact, eq. 3.11)."""
    lem = Lemniscate((0.0, 0.0), 4.0, 240.0)
    phi, h = math.radians(phi_deg), 0.1
    for t in np.linspace(0.0, 240.0, 31):
        ref = desired_posture(leader_on(lem, t), l, phi)
        heading, speed, w, v_dot = fd_slot(lem, t, l, phi, h)
        assert abs(wrap_angle(ref.theta - heading)) < 1e-7
        assert ref.v == pytest.approx(speed, abs=1e-7)
        assert ref.w == pytest.approx(w, abs=1e-6)
        assert ref.v_dot == pytest.approx(v_dot, abs=1e-6)


def test_ignoring_leader_rates_would_fail():
    """Control experiment for the test above: with vl' = wl' = 0 wd is visibly off."""
    lem = Lemniscate((0.0, 0.0), 4.0, 240.0)
    worst = 0.0
    for t in np.linspace(0.0, 240.0, 31):
        st = leader_on(lem, t)
        exact = desired_posture(st, 1.0, math.radians(135))
        st.v_dot = st.w_dot = 0.0
        worst = max(worst, abs(desired_posture(st, 1.0, math.radians(135)).w - exact.w))
    assert worst > 1e-3


def test_wd_dot_for_leader_with_constant_rates():
    """With vl'' = wl'' = 0 (the stated assumption) vd' and wd' are exact.

    wd and vd do not depend on the leader's position, only on (thl, vl, wl, vl', wl'),
    so their time derivatives can be differenced from the analytic leader state.
    """
    v0, a, w0, b, th0 = 0.1, 0.004, 0.05, -0.002, 0.3

    def leader(t):
        return LeaderState(0.0, 0.0, th0 + w0 * t + 0.5 * b * t * t, v0 + a * t, w0 + b * t,
                           a, b)

    h = 0.01
    for l, phi_deg in S4_SLOTS:
        phi = math.radians(phi_deg)
        for t in np.linspace(0.0, 20.0, 11):
            refs = [desired_posture(leader(t + k * h), l, phi) for k in range(-2, 3)]
            vd = np.array([r.v for r in refs])
            wd = np.array([r.w for r in refs])
            assert refs[2].v_dot == pytest.approx(_d(vd, h)[0], abs=1e-8)
            assert refs[2].w_dot == pytest.approx(_d(wd, h)[0], abs=1e-7)
            assert abs(refs[2].w_dot) > 1e-5


def test_curvature_sign_outside_and_inside_slots():
    """CCW leader on r = 4: slots outside (r 5) and inside (r 3) turn with the leader.

    The printed "+" of eq. 3.11 would give wd = -wl cos(2 angle), varying around the circle.
    """
    wl = 2 * math.pi / 180.0
    for t in np.linspace(0.0, 180.0, 13):
        leader = leader_on(S4_CIRCLE, t)
        outside = desired_posture(leader, 1.0, math.radians(-90))     # right of a CCW leader
        inside = desired_posture(leader, 1.0, math.radians(90))
        assert math.hypot(outside.x, outside.y) == pytest.approx(5.0)
        assert math.hypot(inside.x, inside.y) == pytest.approx(3.0)
        assert outside.w == pytest.approx(wl, rel=1e-12)
        assert inside.w == pytest.approx(wl, rel=1e-12)
        assert outside.v == pytest.approx(5.0 * wl) and inside.v == pytest.approx(3.0 * wl)
    # clockwise leader: the follower turns clockwise too
    cw = Circle((0.0, 0.0), 4.0, 180.0, clockwise=True)
    ref = desired_posture(leader_on(cw, 10.0), 1.0, math.radians(90))   # outside for CW
    assert ref.w == pytest.approx(-wl, rel=1e-12) and ref.v == pytest.approx(5 * wl)


def test_reverse_posture():
    leader = leader_on(S4_CIRCLE, 30.0)
    fwd = desired_posture(leader, 1.0, math.radians(195))
    rev = desired_posture(leader, 1.0, math.radians(195), reverse=True)
    assert (rev.x, rev.y) == (fwd.x, fwd.y)
    assert wrap_angle(rev.theta - fwd.theta) == pytest.approx(math.pi)
    assert rev.v == pytest.approx(-fwd.v) and rev.w == pytest.approx(fwd.w)


def test_degenerate_slot_keeps_leader_heading():
    stopped = LeaderState(1.0, 2.0, 0.7, 0.0, 0.0, 0.0, 0.0)
    ref = desired_posture(stopped, 1.0, math.radians(135))
    assert ref.theta == pytest.approx(0.7)
    assert (ref.v, ref.w, ref.v_dot, ref.w_dot) == (0.0, 0.0, 0.0, 0.0)
    assert (ref.x, ref.y) == pytest.approx(slot_position((1.0, 2.0, 0.7), 1.0,
                                                         math.radians(135)))
    # slot at the instantaneous centre of rotation (right side, v = -l w)
    icr = LeaderState(0.0, 0.0, 0.4, 0.3, -0.3, 0.01, 0.0)
    ref = desired_posture(icr, 1.0, math.radians(-90))
    assert ref.theta == pytest.approx(0.4) and ref.v == 0.0 and ref.w == 0.0
    for val in (ref.x, ref.y, ref.theta, ref.v, ref.w):
        assert math.isfinite(val)


def test_slot_position_of_arrays_matches_floats():
    """metrics.slot_errors evaluates eq. 3.6 - 3.7 on arrays of leader poses."""
    xl, yl = np.array([0.0, 1.0, -2.0]), np.array([0.5, -1.0, 3.0])
    thl = np.array([0.0, 2.0, -3.0])
    xs, ys = slot_position((xl, yl, thl), 0.7, math.radians(210))
    for k in range(3):
        assert (xs[k], ys[k]) == pytest.approx(
            slot_position((xl[k], yl[k], thl[k]), 0.7, math.radians(210)), abs=1e-15)


# --- leader-state filter ---------------------------------------------------------------------

RATE = 30.0                      # [Hz]
SIGMA_P = 0.005                  # [m]
SIGMA_TH = math.radians(1.0)     # [rad]


def noisy_run(traj, t_end, seed=3, with_cmd=False, filt=None, wind=0):
    rng = np.random.default_rng(seed)
    filt = filt or LeaderStateFilter()
    ts = np.arange(0.0, t_end, 1.0 / RATE)
    out, meas, truth = [], [], []
    for t in ts:
        r = traj.sample(t)
        z = (r.x + rng.normal(0, SIGMA_P), r.y + rng.normal(0, SIGMA_P),
             r.theta + rng.normal(0, SIGMA_TH) + 2 * math.pi * wind)
        cmd = (r.v, r.w) if with_cmd else (None, None)
        out.append(filt.update(t, *z, *cmd))
        meas.append(z)
        truth.append(r)
    return ts, out, np.array(meas), truth


def test_filter_estimates_circle_velocities_within_5_percent():
    ts, out, meas, truth = noisy_run(S4_CIRCLE, 90.0)
    v_true, w_true = truth[0].v, truth[0].w
    settled = ts > 30.0
    v = np.array([o.v for o in out])[settled]
    w = np.array([o.w for o in out])[settled]
    assert np.max(np.abs(v / v_true - 1)) < 0.05
    assert np.max(np.abs(w / w_true - 1)) < 0.05
    # smoother than raw finite differences of the measured heading
    w_raw = np.array([wrap_angle(b - a) for a, b in zip(meas[:-1, 2], meas[1:, 2])]) * RATE
    assert np.std(w) < np.std(w_raw[settled[1:]]) / 100
    # rates of a constant-speed circle are ~0, pose estimate better than the raw noise
    assert np.max(np.abs([o.w_dot for o in out[-600:]])) < 0.1 * w_true
    assert np.max(np.abs([o.v_dot for o in out[-600:]])) < 1e-3            # [m/s^2]
    ex = np.array([o.x - r.x for o, r in zip(out, truth)])[settled]
    eth = np.array([wrap_angle(o.theta - r.theta) for o, r in zip(out, truth)])[settled]
    assert np.std(ex) < SIGMA_P and np.std(eth) < SIGMA_TH / 2
    # the run crosses theta = +-pi (heading goes 90 -> 270 deg) and stays wrapped
    assert all(-math.pi < o.theta <= math.pi for o in out)
    assert min(o.theta for o in out) < -2.5 and max(o.theta for o in out) > 2.5


def test_filter_desired_posture_is_smooth():
    """Fig. 4.15's problem: wd built from the filtered leader state is close to the truth,
    while wd built from raw finite differences of the noisy poses is useless."""
    ts, out, meas, _ = noisy_run(S4_CIRCLE, 60.0)
    wl = 2 * math.pi / 180
    phi = math.radians(135)
    dt = 1.0 / RATE
    # raw leader state: differences of measured poses, then differences of those
    v_raw = np.hypot(*np.diff(meas[:, :2], axis=0).T) / dt
    w_raw = np.array([wrap_angle(b - a) for a, b in zip(meas[:-1, 2], meas[1:, 2])]) / dt
    vdot_raw, wdot_raw = np.diff(v_raw) / dt, np.diff(w_raw) / dt
    err_f, err_raw = [], []
    for k, (t, o) in enumerate(zip(ts, out)):
        if t <= 30.0:
            continue
        true_wd = desired_posture(leader_on(S4_CIRCLE, t), 1.0, phi).w
        err_f.append(desired_posture(o, 1.0, phi).w - true_wd)
        raw = LeaderState(*meas[k], v_raw[k - 1], w_raw[k - 1], vdot_raw[k - 2], wdot_raw[k - 2])
        err_raw.append(desired_posture(raw, 1.0, phi).w - true_wd)
    err_f, err_raw = np.array(err_f), np.array(err_raw)
    assert np.std(err_f) < 0.05 * wl
    assert np.max(np.abs(err_f)) < 0.15 * wl
    assert np.std(err_f) < np.std(err_raw) / 100


def test_filter_heading_winding_does_not_matter():
    _, a, _, _ = noisy_run(S4_CIRCLE, 20.0)
    _, b, _, _ = noisy_run(S4_CIRCLE, 20.0, wind=3)
    assert a[-1].w == pytest.approx(b[-1].w, abs=1e-9)
    assert wrap_angle(a[-1].theta - b[-1].theta) == pytest.approx(0.0, abs=1e-9)


def test_filter_commands_drive_prediction():
    """With the commanded (v, w) the estimate is right from the start; without, it lags."""
    _, with_cmd, _, truth = noisy_run(S4_CIRCLE, 3.0, with_cmd=True)
    _, without, _, _ = noisy_run(S4_CIRCLE, 3.0)
    assert with_cmd[-1].v == pytest.approx(truth[0].v, rel=0.05)
    assert with_cmd[-1].w == pytest.approx(truth[0].w, rel=0.05)
    assert abs(without[-1].v / truth[0].v - 1) > 0.05


def test_filter_tracks_acceleration():
    """A leader speeding up on a straight line: v_dot is the acceleration; without commands v
    lags by the documented 2 tau_pos a, with commands it does not lag."""
    acc = 0.005                                       # [m/s^2]
    tau = 1.0                                         # [s] tau_pos
    for with_cmd in (False, True):
        filt = LeaderStateFilter(tau_pos=tau)
        rng = np.random.default_rng(7)
        for t in np.arange(0.0, 30.0, 1.0 / RATE):
            s, v = 0.05 * t + 0.5 * acc * t * t, 0.05 + acc * t
            cmd = (v, 0.0) if with_cmd else (None, None)
            st = filt.update(t, s + rng.normal(0, SIGMA_P), rng.normal(0, SIGMA_P),
                             rng.normal(0, SIGMA_TH), *cmd)
        assert st.v_dot == pytest.approx(acc, rel=0.3)
        lag = 0.0 if with_cmd else 2 * tau * acc
        assert st.v == pytest.approx(v - lag, abs=0.2 * 2 * tau * acc)


def test_filter_first_sample_time_and_nan():
    filt = LeaderStateFilter()
    assert filt.state is None
    st = filt.update(1.0, 2.0, 3.0, 4.0)
    assert (st.x, st.y, st.theta, st.v, st.w) == pytest.approx((2.0, 3.0, 4.0 - 2 * math.pi,
                                                                0.0, 0.0))
    st2 = filt.update(1.1, 2.01, 3.0, 4.0)
    # non-increasing time: ignored, the last state is returned
    assert filt.update(1.1, 9.0, 9.0, 0.0) is st2
    assert filt.update(1.05, 9.0, 9.0, 0.0) is st2
    # time jumping far backwards (looping bag): re-initialised on that sample
    st3 = filt.update(0.0, 5.0, 6.0, 0.5)
    assert (st3.x, st3.y, st3.theta, st3.v) == (5.0, 6.0, 0.5, 0.0)
    # commands initialise the velocities
    st4 = LeaderStateFilter().update(0.0, 0.0, 0.0, 0.0, 0.2, 0.1)
    assert (st4.v, st4.w) == (0.2, 0.1)
    for bad in [(float('nan'), 0, 0, 0), (2.0, float('nan'), 0, 0), (2.0, 0, 0, float('inf')),
                (2.0, 0, 0, 0, float('nan'), 0.0)]:
        with pytest.raises(ValueError):
            filt.update(*bad)
    with pytest.raises(ValueError):
        filt.update(2.0, 0, 0, 0, 0.1, None)
    with pytest.raises(ValueError):
        LeaderStateFilter(tau_heading=0.0)


def test_filter_gap_reinitialises_pose_keeps_velocity():
    filt = LeaderStateFilter()
    ts = np.arange(0.0, 40.0, 1.0 / RATE)
    for t in ts:
        r = S4_CIRCLE.sample(t)
        filt.update(t, r.x, r.y, r.theta)
    before = filt.state
    r = S4_CIRCLE.sample(ts[-1] + 5.0)                 # 5 s without measurements (> max_dt)
    st = filt.update(ts[-1] + 5.0, r.x, r.y, r.theta)
    assert (st.x, st.y, st.theta) == pytest.approx(r.pose, abs=1e-12)
    assert (st.v, st.w) == (before.v, before.w)
    assert (st.v_dot, st.w_dot) == (0.0, 0.0)
