"""The e-puck2 Wi-Fi driver's ROS-free modules (facts: the e-puck2 protocol reference, cited in
each module):

  protocol     the 21-byte command, the sensor / image / empty replies, the reply-stream reader
  wheels       unicycle commands <-> wheel steps (physically correct, curvature-keeping
               saturation at the firmware clamp), odometry from the int16 step counters
  driver_core  the driver without sockets or ROS: commands, watchdog, stream, link state
  link         the TCP link: connect, read into the core, reconnect with backoff for ever
  firmware     the firmware as a client sees it (the emulator's model)
  emulator     a TCP server speaking the protocol around a Firmware

The nodes: nodes/epuck2_driver (the driver), nodes/emulator (standalone emulators).
"""
