"""Seeded soak scenarios: random failures and recoveries (issue 4), as ordinary scenario files.

``soak_scenario`` takes a base scenario (robots, formation, trajectory, gains) and adds events
every U(gap_min, gap_max) seconds of simulated time from ``start`` on: with no robot failed,
a random robot's controller is killed (any role, the leader included); with ``max_failed``
failed, a random failed robot is launched again (it joins as a new robot, thesis section 4.3);
otherwise either, at random. The last ``settle`` seconds have no event, so the run ends
re-formed. Every event is checked on its own: each kill detected within ``DETECT`` (from the
robot's last heartbeat to the first role table without it), each launched robot holding a role
or standby within ``JOIN``, the team re-formed within ``REFORM`` of each event; and, over the
whole run, no contact and never closer than the profile's bound (``min_distance: profile``);
the runner adds the role-conflict check itself. The same seed gives the same scenario.
"""
import random

DETECT = 0.3      # [s] a kill's detection (the S4 cases measure 0.16 - 0.18 s)
JOIN = 1.0        # [s] a launched robot on a role or on standby
REFORM = 60.0     # [s] re-formed after each event (generic profile)


def soak_events(robots, duration, seed, start=60.0, gap=(20.0, 60.0), settle=120.0,
                max_failed=2):
    """The event list: [{'t': ..., 'kill': robot} | {'t': ..., 'launch': robot}]."""
    if not 1 <= max_failed < len(robots):
        raise ValueError('max_failed must be 1 .. %d (one robot must stay up), got %r'
                         % (len(robots) - 1, max_failed))
    rng = random.Random(seed)
    failed, events = [], []
    t = start
    while t <= duration - settle:
        up = [r for r in robots if r not in failed]
        kill = not failed or (len(failed) < max_failed and rng.random() < 0.5)
        if kill:
            robot = rng.choice(up)
            failed.append(robot)
        else:
            robot = rng.choice(failed)
            failed.remove(robot)
        events.append({'t': round(t, 2), 'kill' if kill else 'launch': robot})
        t += rng.uniform(*gap)
    return events


def soak_scenario(base, duration, seed, **kw):
    """A scenario mapping: ``base`` (a scenario mapping, its events and expectations dropped)
    with the soak's events and expectations."""
    scn = {k: v for k, v in base.items() if k not in ('events', 'expect', 'duration')}
    scn['name'] = '%s_soak_%d' % (base['name'], seed)
    scn['seed'] = seed
    scn['duration'] = float(duration)
    scn['events'] = soak_events(base['robots'], duration, seed, **kw)
    scn['expect'] = []
    for e in scn['events']:
        if 'kill' in e:
            scn['expect'].append({'after': e['t'], 'detected_within': DETECT})
        else:
            scn['expect'].append({'after': e['t'], 'joined_within': JOIN})
        scn['expect'].append({'after': e['t'], 'reformed_within': REFORM})
    scn['expect'].append({'always': {'min_distance': 'profile', 'max_contacts': 0}})
    return scn
