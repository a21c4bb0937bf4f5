"""The overhead localization's ROS-free modules (facts: shared/reference/overhead_localization.md,
cited in each module):

  tags     tag36h11 bitmaps in the official orientation, from OpenCV's dictionary
  camera   the pinhole camera over the floor: projection, back-projection to z = h, homography
  render   synthetic overhead images of tagged robots (tests, benchmarks, the simulator later)
  detect   ArucoDetector with selectable corner refinement (and an edge-line fit), quad checks
  pose     planar pose from the corners by the floor-plane method; the roster's Localizer
  filter   a per-robot constant-velocity pose filter: gating, persistent jumps, stale flag
  roster   tag id -> robot (RobotTag list), tag size and height, from a roster mapping
  tracker  search windows, banded full-frame scans, duplicate-id rule, filters: per frame

OpenCV (cv2 with aruco) is imported only inside tags, render and detect functions, so camera,
pose, filter and roster import without it.
"""
