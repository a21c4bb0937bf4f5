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
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- cv2 with the aruco module: opencv-python-headless 4.10.0.84 (pip, pinned in the
       repository's requirements.txt, installed in its venv, see NOTES.md); Debian's
       python3-opencv 4.6 has no ArucoDetector. -->
</package>
