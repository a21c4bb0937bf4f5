"""Starting a rospy node so that it leaves the ROS master completely when it stops: the one
module of formation_control that talks to ROS (the nodes' shared start).

rospy subscribes every node that logs to the parameter ``/rosout_disable_topics_generation``
(``rospy/impl/rosout.py``, through ``get_param_cached``) and never unsubscribes it. The master
therefore keeps a stopped node's name with its old XML-RPC address; when a node of that name
starts again, the master sends "shutdown: new node registered with same name" to that address,
which by then may belong to another node, and that other node exits (ros/ros_comm#2067, #2241).
Here that is a relaunched robot shutting down a team-mate. A node started with ``init_node``
unsubscribes the parameter as it shuts down, so nothing of it stays on the master.
"""
import rospy
import rospy.core
import rospy.impl.simtime
import rospy.rostime

# The one parameter rospy itself subscribes (our nodes read their parameters uncached).
ROSPY_CACHED_PARAMS = ('/rosout_disable_topics_generation',)
_own_clock = False      # init_node(clock_source=True) with /use_sim_time: set_time keeps time


def init_node(name, clock_source=False, **kwargs):
    """``rospy.init_node(name, **kwargs)``, and unsubscribe rospy's cached parameters on
    shutdown (before rospy unregisters the topics and services, which removes the node).
    ``clock_source``: the node publishes /clock itself (the simulator) and keeps its own ROS
    time with ``set_time``: rospy would subscribe it to its own /clock, a delivery to itself
    per message, in the process that holds the whole team's time."""
    global _own_clock
    rospy.init_node(name, **kwargs)
    rospy.on_shutdown(_leave_master)
    sub = getattr(rospy.impl.simtime, '_clock_sub', None)    # set only with /use_sim_time
    if clock_source and sub is not None:
        sub.unregister()
        rospy.impl.simtime._clock_sub = None
        _own_clock = True


def set_time(stamp):
    """ROS time of a clock-source node (``init_node(clock_source=True)``), set as it publishes
    ``stamp`` on /clock: what rospy's own /clock callback does."""
    if _own_clock:
        rospy.rostime._set_rostime(stamp)


def linked_publishers(sub):
    """The names of the nodes publishing to our subscriber ``sub`` over links that are up:
    connected, their header read, not closed (a killed node's link closes, a stalled one's
    stays open). Not ``get_num_connections``: it counts a link before its TCP connection is
    made (rospy's create_transport), and a message sent meanwhile is lost."""
    impl = sub.impl
    if impl is None:
        return set()
    return {c.callerid_pub for c in list(impl.connections or ())
            if not c.done and c.callerid_pub != 'unknown'}     # (rospy's value before the header)


def publisher_linked(sub, node):
    """Whether node ``node`` (its name, e.g. '/robot0/controller') publishes to our subscriber
    ``sub`` over a link that is up."""
    return node in linked_publishers(sub)


def _leave_master():
    master = rospy.get_master().target
    for key in ROSPY_CACHED_PARAMS:
        try:
            master.unsubscribeParam(rospy.get_caller_id(), rospy.core.get_node_uri(), key)
        except Exception as e:      # a master already gone has nothing left to forget
            rospy.logdebug('unsubscribing %s at shutdown: %s', key, e)
