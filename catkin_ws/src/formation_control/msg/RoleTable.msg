# The team's role table, published latched on /team/roles by /team/role_manager.
# Robots act only on the newest epoch they have seen.
std_msgs/Header header
# Monotonically increasing; a new epoch on every change of the table.
uint32 epoch
# One robot name per role: index = rank, 0 = leader; "" = vacant role.
string[] slots
# Robots alive but without a role (more robots than roles).
string[] standby
# "failover" (roles change only on failure/join) or "rotate" (periodic leader switch).
string mode
