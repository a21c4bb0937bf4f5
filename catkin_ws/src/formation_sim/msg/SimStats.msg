# Published latched on /sim/stats by /sim (about once per wall second, and on every change).
std_msgs/Header header
# Simulated time since start [s] and physics steps done.
float64 sim_time
uint64 steps
# Whether simulated time is held.
bool paused
# The instant [s] time is to be held at (/sim/pause_at), NaN when none: the runner resumes time
# only once this says the simulator has it (else time could run past a close next event).
float64 pause_at
# Real-time factor over the last report interval (simulated s per wall s).
float64 real_time_factor
# The requested speed-up (0 = as fast as possible).
float64 speedup
# Contacts counted since start (each begins once), current contacts, bounds exits.
uint32 robot_contacts
uint32 obstacle_contacts
uint32 bounds_exits
# Smallest distance between two robots' centres over every physics step so far [m]
# (inf with one robot): exact, unlike one computed from a recording.
float64 min_robot_distance
# Robots simulated.
string[] robots
