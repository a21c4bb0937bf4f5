"""formation_sim: the team's kinematic simulator and scenario tools (a backend beside
epuck2_driver and overhead_localization; depends on formation_control, never the reverse).

ROS-free modules:
  world          the physics, vectorised over robots: exact unicycle steps, wheel clamp, contacts
  pose_sensor    ideal localization with noise, latency, dropout and dropped robots
  lockstep       when simulated time may advance (answers, role manager, wait for the team)
  pacing         outputs at fixed periods of simulated time, speed-up and real-time factor
  sim_config     the simulator's options: parameter, else the scenario's sim:, else the default
  simulator      the simulator's loop without ROS
  sim_messages   its outputs as ROS messages (message packages only)
  recording      what a run's bag records (the runner's --bag-topics, --bag-compression)
  bagio          reading a ROS 1 bag without ROS (the rosbags library), stamps, bad input
  runlog         a recorded run.bag as arrays (through bagio)
  bagcheck       check_bag: a user's recorded run checked and summarised (make check-bag)
  replay         recorded inputs fed to the controller and role-manager cores (replay tests)
  metrics        slot, tracking and distance errors, re-formation, detection latency, checks
  report         report.json of a run: metrics, the scenario's checks, role changes
  plots          paths, errors and inputs, roles, minimum distance (matplotlib)
  soak           seeded soak scenarios of random failures and recoveries
  markers        what the rviz monitor draws: points, failed robots, trails
  processes      free ports and process-group stop for the runner, tests and benchmarks
ROS side:
  runner         runs a scenario: its own master, rosbag, team.launch, events, then report
Nodes: sim, run_scenario, make_soak, monitor, check_bag.
"""
