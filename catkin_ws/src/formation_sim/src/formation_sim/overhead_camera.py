"""The simulator's overhead camera (``localization: camera``), without ROS: the images a real
camera of the scenario's ``camera:`` setup (formation_control.camera_setup) would take of the
robots' tags (each at its robot's pose and the tag height) and of the floor's reference tags,
drawn with overhead_localization.render.FrameRenderer, and the intrinsics for camera_info.

The tags are the official tag36h11 images (overhead_localization.tags, made at run time from
OpenCV's dictionary turned to the official orientation): the printed image's "up" is the
robot's forward (INTERFACE.md).
"""
import numpy as np

from overhead_localization.camera import Intrinsics, PinholeCamera
from overhead_localization.render import FrameRenderer, RobotView, Scene

FRAME_ID = 'overhead_camera'   # INTERFACE.md: the camera's optical frame


class OverheadCamera:
    """Images of ``setup`` (CameraSetup) showing ``tags`` (TeamTags) of robots ``names`` (the
    simulator's order); ``disc_radius`` [m]: the robot's dark body around its tag."""

    def __init__(self, setup, tags, names, disc_radius):
        self.setup = setup
        intr = Intrinsics.centred(setup.width, setup.height, setup.f)
        x, y, z = setup.position
        self.camera = PinholeCamera.overhead(intr, z, x, y, setup.tilt_deg[0], setup.tilt_deg[1],
                                             setup.yaw_deg)
        by_name = {r.name: r for r in tags.robots}
        missing = [n for n in names if n not in by_name]
        if missing:
            raise ValueError('camera: no tag for %s. Fix: give every robot a tag_id in the '
                             'roster' % ' '.join(missing))
        # a robot's tag is mounted heading_offset off its forward: it is seen turned by that
        self.robots = [(by_name[n].tag_id, by_name[n].heading_offset) for n in names]
        self.height = tags.height
        scene = Scene(tag_size=tags.size, disc_radius=disc_radius)
        floor = [(RobotView(t.id, t.x, t.y, 0.0, 0.0), t.size) for t in setup.reference_tags]
        self.renderer = FrameRenderer(self.camera, scene, setup.blur, setup.noise,
                                      setup.exposure, setup.seed, floor)

    def image(self, poses):
        """The mono8 image (H x W uint8) of the robots at ``poses``: (index, x, y, theta) of
        each robot in view (the others' tags covered)."""
        return self.renderer.frame([
            RobotView(self.robots[i][0], x, y, theta - self.robots[i][1], self.height)
            for i, x, y, theta in poses])

    @property
    def K(self):
        """The 3 x 3 intrinsic matrix (camera_info K; no distortion)."""
        return np.asarray(self.camera.K, float)
