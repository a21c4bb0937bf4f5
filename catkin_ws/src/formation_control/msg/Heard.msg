# Published on /team/role_manager/heard by the role manager: the newest heartbeat stamp it has
# processed from each robot. In lockstep the simulator waits for it, so that a role manager that
# reads heartbeats late (a loaded machine running faster than real time) never sees a live
# robot as failed.
std_msgs/Header header
string[] robots
float64[] stamps
# [s] the newest tick (/team/poses stamp) the role manager has decided the roles at, and the
# epoch of its newest table then (README "Tick order"); -1 / 0 before either.
float64 tick
int32 epoch
