<?xml version="1.0"?>
<package format="2">
  <name>overhead_localization</name>
  <version>0.1.0</version>
  <description>
    Planar poses of the robots from an overhead camera: AprilTag tag36h11 detection (OpenCV
    ArucoDetector), the corners' rays intersected with the plane at the tag's height, heading
    from the tag's edges (no 6-DoF PnP). Independent of the formation-control and driver
    packages.
  </description>
  <maintainer email="dev@formation-control.example.org">Formation Control developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- nodes/calibrate's optional ROS mode (one frame from the camera's topics) -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <!-- cv2 with the aruco module: opencv-python-headless (pip, pinned, see NOTES.md); Debian's
       python3-opencv is not checked yet. The ROS side (rospy, sensor_msgs, geometry_msgs,
       tf2_msgs) arrives with the node. -->
</package>
