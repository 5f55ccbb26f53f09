# ACF sidecar of YCB 021_bleach_cleanser (format: acfbt/tasks/objects/sidecar.py). Object
# frame: the scan's xy bounds centred on the origin, its lowest point on z = 0 (the default
# transform); metres. Measured from the scan: an oval body 9.6 by 6.5 cm, 25 cm tall with
# the cap.
units: m
category: bottle
mass: 0.20            # kg, the plastic bottle
friction: 1.0
parts:
  container:
    keypoint: [0.0, 0.0, 0.125]                # centre of the container geometry
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.25]]   # bottom -> top
    faces: rest
    cavity: closed                              # scanned closed, with its cap
