"""What a run's bag records (no ROS): the runner's topic sets (``run_scenario --bag-topics``,
``--bag-compression``) and the topics check_bag requires of any bag.

'camera' adds the overhead camera's images and camera_info to 'minimal' (bags/ keeps a short
camera-mode run for the image replay). 'all' is what the runner always recorded (INTERFACE.md "Scenarios": every robot's ground_truth,
pose and mobile_base/cmd_vel, /team/roles, /team/heartbeat, /team/leader_state, /tf); 'minimal'
leaves out /tf and /rosout (rviz, logs), which nothing reads back: what the report, check_bag
and the replay tests read (``report``, ``bagcheck``, ``replay``).
"""
from formation_control.launch_modes import localization_mode

SCENARIO_TOPIC = '/run/scenario'   # std_msgs/String, latched by the runner: the scenario file
TRUTH_TOPIC = '/sim/truth'        # formation_sim/TruthBatch: the verdicts' ground truth, lossless
# (/overhead_localization/frames: which robots the camera saw in each image, camera mode)
RECORDED_MINIMAL = ['/team/roles', '/team/heartbeat', '/team/leader_state', '/sim/contacts',
                    '/sim/stats', TRUTH_TOPIC, SCENARIO_TOPIC, '/overhead_localization/frames']
RECORDED_PER_ROBOT = ['ground_truth', 'pose', 'mobile_base/cmd_vel', 'controller/state',
                      'driver/status']
CAMERA_TOPICS = ['/overhead_camera/image_raw', '/overhead_camera/camera_info']
# 'camera': minimal plus the overhead camera's images (1080p: 2 MB each; a noise-free render
# compresses to about 7 kB with bz2, a noisy one hardly at all)
BAG_TOPICS = {'all': RECORDED_MINIMAL + ['/tf', '/rosout'], 'minimal': RECORDED_MINIMAL,
              'camera': RECORDED_MINIMAL + CAMERA_TOPICS}
BAG_COMPRESSION = ('none', 'lz4', 'bz2')     # rosbag compress --lz4 / --bz2, after the run
# [s] the runner's /clock period in camera mode and in hil, unless --clock-period or
# sim.clock_period: the localization's and the drivers' timers and, in camera mode, the role
# manager poll their clocks (replay.py polls at its multiples)
CLOCK_PERIOD = 0.02
# check_bag: without these a bag is not a run of the team (and per robot pose or ground_truth)
TEAM_TOPICS = ['/team/roles', '/team/heartbeat']


def runner_clock_period(scn, sim, localization):
    """The runner's /clock period [s] for scenario ``scn`` run with ``sim`` ('true' | 'hil')
    and ``localization`` ('' = the scenario's): the scenario's ``sim.clock_period``, else 0
    (/clock only with the simulator's outputs) in ideal localization in the simulator, where
    every node acts at the ticks of /team/poses and nothing observes the physics steps between
    them (a /clock every 20 ms was about a tenth of the team's messages), else CLOCK_PERIOD."""
    if 'clock_period' in scn.sim:
        return float(scn.sim['clock_period'])
    ideal = localization_mode(localization, scn.localization) == 'ideal'
    return 0.0 if ideal and sim == 'true' else CLOCK_PERIOD


def bag_topics(which, robots):
    """The topics to record for ``which`` ('all' or 'minimal') and ``robots``."""
    if which not in BAG_TOPICS:
        raise ValueError('bag topics %r: not one of %s' % (which, sorted(BAG_TOPICS)))
    return list(BAG_TOPICS[which]) + ['/%s/%s' % (r, t) for r in robots
                                      for t in RECORDED_PER_ROBOT]
