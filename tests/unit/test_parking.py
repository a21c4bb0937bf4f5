"""formation_control.parking and the standby robot's drive there (issue 14: standby robots out
of the team's way)."""
import math

import pytest

from formation_control.formation_controller import PARKING, FormationController
from formation_control.kinematics import integrate_unicycle
from formation_control.parking import PARK_CLEARANCE, circle_parking
from formation_control.profiles import get_profile
from formation_control.scenario import ScenarioError, Slot, load, parse
from formation_control.trajectories import make_trajectory

EPUCK = get_profile('epuck2')
E4 = {'type': 'circle', 'center': [0.0, 0.0], 'radius': 0.4, 'period': 180}
SQUARE = [Slot(0.15, math.radians(270)), Slot(0.212, math.radians(225)),
          Slot(0.15, math.radians(180))]


def test_places_on_a_circle_lie_clear_of_the_formations_reach():
    """The square reaches 0.15 m outwards (to the right of a counter-clockwise circle) and not
    inwards: the places are inside, PARK_CLEARANCE radii from the path, apart from each other."""
    places = circle_parking(make_trajectory(E4), SQUARE, EPUCK.radius, 6)
    assert len(places) == 6
    for x, y, _ in places:
        assert math.hypot(x, y) == pytest.approx(0.4 - PARK_CLEARANCE * EPUCK.radius)
    gaps = [math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in zip(places, places[1:])]
    assert min(gaps) > 2 * EPUCK.radius


def test_a_formation_reaching_inwards_parks_outside():
    inward = [Slot(0.15, math.radians(90)), Slot(0.15, math.radians(180))]    # to the left
    (x, y, _), = circle_parking(make_trajectory(E4), inward, EPUCK.radius, 1)
    assert math.hypot(x, y) == pytest.approx(0.4 + PARK_CLEARANCE * EPUCK.radius)


def test_other_trajectories_have_no_default_place():
    line = make_trajectory({'type': 'line', 'start': [0, 0], 'heading_deg': 0, 'speed': 0.1})
    assert circle_parking(line, SQUARE, EPUCK.radius, 3) is None


def test_standby_robots_start_at_their_place_and_a_given_place_wins():
    scn = load('e4_standby_six')
    for r in ('robot4', 'robot5'):
        assert scn.initial_pose(r) == scn.parking_place(r)
        x, y, _ = scn.parking_place(r)
        assert math.hypot(x, y) < 0.4 - 0.1        # inside the circle, off the path
    data = {'name': 'p', 'robots': ['a', 'b'], 'profile': 'epuck2', 'formation': 'square_epuck',
            'trajectory': E4, 'duration': 10, 'parking': {'b': {'x': 1.0, 'y': 2.0}}}
    assert parse(dict(data)).parking_place('b') == (1.0, 2.0, 0.0)
    with pytest.raises(ScenarioError, match='parking.c.*unknown robot'):
        parse(dict(data, parking={'c': {'x': 1.0, 'y': 2.0}}))
    with pytest.raises(ScenarioError, match='parking.b'):
        parse(dict(data, parking={'b': {'x': 1.0}}))


def test_a_standby_robot_drives_forward_to_its_place_and_waits_there():
    """From the path (where it was left standing) to the place, forward only; then it holds;
    without the standby flag (no table yet) it holds still where it is."""
    place = (0.0, -0.19, 0.0)
    fc = FormationController(EPUCK, make_trajectory(E4), SQUARE, {}, place)
    pose = (0.4, 0.0, math.pi / 2)
    assert fc.step(0.0, pose, -1).mode == 'waiting'            # not on standby: still
    modes = []
    for _ in range(int(30.0 / 0.02)):
        out = fc.step(0.0, pose, -1, standby=True)
        assert out.v >= 0.0
        modes.append(out.mode)
        pose = integrate_unicycle(*pose, out.v, out.w, 0.02)
    assert modes[0] == PARKING and modes[-1] == 'waiting'
    assert math.hypot(pose[0] - place[0], pose[1] - place[1]) <= EPUCK.radius
