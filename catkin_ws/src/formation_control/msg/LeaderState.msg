# Published on /team/leader_state by the robot acting on role 0: what followers build
# their desired posture from (thesis eq. 3.6-3.11).
std_msgs/Header header
# The leader's name and the role-table epoch it leads in.
string robot
uint32 epoch
# The leader's filtered planar pose in frame world [m, m, rad].
float64 x
float64 y
float64 theta
# Its filtered linear and angular velocity [m/s, rad/s].
float64 v
float64 w
# Their rates [m/s^2, rad/s^2].
float64 v_dot
float64 w_dot
