# What /overhead_localization made of one camera image, published after that image's poses and
# TF (so the simulator's lockstep knows which robots owe an answer to it).
Header header            # stamp: the image's; frame_id: world
string[] robots          # robots whose pose and TF were published for this image
string[] detected        # robots whose tag was found in this image
bool full_scan           # the whole image was searched (else only windows around the robots)
float32 processing_time  # [s wall] from the image's arrival to the publication of its poses
