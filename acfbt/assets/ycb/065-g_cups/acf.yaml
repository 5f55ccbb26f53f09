# ACF sidecar of YCB 065-g_cups (format: acfbt/tasks/objects/sidecar.py). Object frame: the
# scan's xy bounds centred on the origin, its lowest point on z = 0 (the default
# transform); metres. Measured from the scan: a 1.5-2 mm wall, outer radius 0.037 at the
# base to 0.038 under the rolled lip (0.043 across) at the rim, 0.074 up; the inner
# floor 0.008 up, over a recessed base.
units: m
category: bowl
mass: 0.016           # kg, a thin plastic cup
friction: 1.0
collision:
  threshold: 0.02     # keeps the thin wall thin
parts:
  container:
    keypoint: [0.0, 0.0, 0.037]                # centre of the container geometry
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.074]]  # bottom -> top
    faces: rest
    cavity: {floor_z: 0.010, rim_z: 0.071, radius_bottom: 0.032, radius_top: 0.033}
