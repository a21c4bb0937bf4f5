# Published on /<robot>/controller/state by each controller at every command: what it did
# and why (for monitoring, plots and the scenario runner's metrics).
std_msgs/Header header
string robot
# The role (0 = leader, -1 = none) and role-table epoch acted on.
int32 role
uint32 epoch
# "tracking", "approaching" (tracking, far from the desired posture: driving forward to it,
# formation_control.approach), "avoiding", "waiting" (no leader state / no role), "holding"
# (reference stopped), "no_pose" (pose stale: robot stopped).
string mode
# The obstacle being avoided ("" when tracking): "obstacle<k>" or a robot name.
string obstacle
# The desired posture [m, m, rad] and its velocities [m/s, rad/s] (leader: the trajectory).
float64 xd
float64 yd
float64 thd
float64 vd
float64 wd
# Tracking errors in the robot frame (eq. 3.3) [m, m, rad].
float64 ex
float64 ey
float64 eth
# The command sent after wheel saturation [m/s, rad/s].
float64 v
float64 w
# The active limit cycle when avoiding: centre [m], radius Rc [m], direction s (+1 cw).
float64 cycle_x
float64 cycle_y
float64 cycle_rc
int8 cycle_s
