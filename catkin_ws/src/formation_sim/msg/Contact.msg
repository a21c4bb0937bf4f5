# Published on /sim/contacts by /sim when a contact begins (robot-robot or robot-obstacle),
# or a robot leaves the arena bounds.
std_msgs/Header header
# "robot" (a and b are robots), "obstacle" (b is "obstacle<k>") or "bounds" (b is empty).
string kind
string a
string b
# Centre distance [m] at detection (for "bounds": the robot's distance outside the arena).
float64 distance
