# Published on /team/poses by the simulator in ideal localization (README "Tick order"): every
# robot's measured pose released at one tick, in one message, so that a controller gets its own
# pose and its obstacles together. The per-robot <robot>/pose topics carry the same poses for
# rviz, bags and users.
# header.stamp: the tick (simulated time the poses were released), frame_id: world.
std_msgs/Header header
string[] robots
# when each pose was measured (before the tick by the sensor's latency): the stamp its
# <robot>/pose carries, so that stamps of one instant compare equal across messages
time[] stamps
float64[] x
float64[] y
float64[] theta
# The role-table epoch the role manager had reached when this tick was released: a controller
# acts on that table (and waits for it) at this tick; -1: no role manager heard, act on the
# newest table.
int32 epoch
