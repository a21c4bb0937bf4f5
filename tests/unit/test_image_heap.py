"""overhead_localization.image_heap: glibc's malloc thresholds for the camera's processes. The
effect (page faults of a full-frame pipeline) is measured in a child process, before and after."""
import subprocess
import sys

CHILD = r'''
import resource, sys
import numpy as np
if sys.argv[1] == 'keep':
    from overhead_localization.image_heap import keep_image_buffers
    assert keep_image_buffers()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for k in range(200):      # a frame's buffers: render, serialise, receive (2 MB each)
    a = np.full((1080, 1920), k % 255, np.uint8)
    b = a.tobytes()
    c = np.frombuffer(b, np.uint8).reshape(1080, 1920).copy()
    del a, b, c
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
'''


def faults(mode):
    out = subprocess.run([sys.executable, '-c', CHILD, mode], capture_output=True, text=True,
                         env={'PYTHONPATH': ':'.join(sys.path)}, check=True)
    return int(out.stdout)


def test_full_frames_no_longer_fault_their_pages_in_every_frame():
    default, kept = faults('default'), faults('keep')
    assert default > 50 * 200          # ~500 pages per 2 MB buffer, several buffers a frame
    assert kept < default / 20, (kept, default)
