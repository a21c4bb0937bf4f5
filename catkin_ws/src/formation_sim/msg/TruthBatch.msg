# Published on /sim/truth by /sim: every robot's ground truth (as on <robot>/ground_truth) over
# the last simulated second, and whatever is left when time is held (the runner's events and the
# end of a run). The verdicts' data (formation_sim.runlog): one message per second instead of one
# per sample and robot, so that rosbag, whose subscriptions queue 100 messages, loses none on a
# loaded machine (it lost ground truth at 30 Hz per robot).
# header.stamp: the simulated time it was sent (at or after its last sample); frame_id world.
std_msgs/Header header
string[] robots
# The samples' times, one per sample.
time[] stamps
# Per sample then per robot: x[i * len(robots) + j] is robot j's x at stamps[i].
# Position [m] and heading [rad] in world, applied body velocities v [m/s], w [rad/s].
float64[] x
float64[] y
float64[] theta
float64[] v
float64[] w
