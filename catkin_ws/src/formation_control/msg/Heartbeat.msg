# Published on /team/heartbeat by every robot's controller, at least 20 Hz.
uint8 OK=0
uint8 NO_POSE=1
uint8 NO_DRIVER=2
uint8 STOPPED=3
std_msgs/Header header
# The robot's name (as in the roster).
string robot
# The role this robot acts on (0 = leader), -1 = none.
int32 role
# The role-table epoch it acts on.
uint32 epoch
# One of the constants above.
uint8 health
# Human-readable reason for a health other than OK (empty when OK).
string reason
