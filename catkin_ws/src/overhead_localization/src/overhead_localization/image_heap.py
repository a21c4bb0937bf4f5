"""Keep the memory of full-frame image buffers in the process (glibc ``mallopt``; no ROS).

A 1920 x 1080 mono8 frame is 2 MB: every frame the camera's publisher and subscriber allocate
and free several buffers that size (the render, the serialised message, the received bytes,
the grey image). glibc returns the freed top of its heap to the kernel once more than twice the
(adaptive) mmap threshold is free, so the next frame's buffers fault their pages in again,
zero-filled: 8.2 M minor page faults in the suite's 260 s camera run, and 81 s of its 319 s of
CPU in the kernel. With the mmap threshold at 64 MB and the trim threshold at 256 MB the heap
keeps those pages: 0.32 M faults, 255 s of CPU, the run 22 % shorter, the same report.
"""
import ctypes

M_TRIM_THRESHOLD = -1     # glibc malloc.h
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 64 << 20     # [bytes] below it a buffer comes from the heap
TRIM_THRESHOLD = 256 << 20    # [bytes] free at the heap's top before it is given back


def keep_image_buffers():
    """Set glibc's mmap and trim thresholds for a process that moves full frames; True when
    set, False where the C library has no ``mallopt`` (not glibc): nothing changes there."""
    try:
        mallopt = ctypes.CDLL(None).mallopt     # the process's own C library, already loaded
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)
                and mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
