"""The overhead localization's ROS-free modules (facts: shared/reference/overhead_localization.md,
cited in each module):

  tags     tag36h11 bitmaps in the official orientation, from OpenCV's dictionary
  camera   the pinhole camera over the floor: projection, back-projection to z = h, homography
  render   synthetic overhead images of tagged robots (tests, benchmarks, the simulator's camera)
  detect   ArucoDetector with selectable corner refinement (and an edge-line fit), quad checks
  pose     planar pose from the corners by the floor-plane method; the roster's Localizer
  camera_info   intrinsics and distortion from CameraInfo (or its YAML), undistortion, Image
                data to a grey numpy image (no cv_bridge)
  calibration   the camera's pose in world from floor reference tags; the camera-pose YAML
  apriltag_lib  the AprilTag C library's detector through pupil-apriltags (optional)
  baseline      apriltag_ros's pose (one PnP solution, yaw from Euler angles), benchmarks only
  filter   a per-robot constant-velocity pose filter: gating, persistent jumps, stale flag
  roster   tag id -> robot (RobotTag list), tag size and height, from a roster mapping
  tracker  search windows, banded full-frame scans, duplicate-id rule, filters: per frame
  node_setup    the node's parameters checked: the roster's tags, the camera pose's source
  image_heap    glibc's malloc thresholds for a process that moves full frames

OpenCV (cv2 with aruco) is imported only inside functions (tags, render, detect, camera_info,
calibration, baseline, tracker), as are yaml and pupil_apriltags, so camera, pose, filter and
roster import without them.
"""
