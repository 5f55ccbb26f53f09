# ACF sidecar of YCB 065-d_cups (format: acfbt/tasks/objects/sidecar.py). Object frame: the
# scan's xy bounds centred on the origin, its lowest point on z = 0 (the default
# transform); metres. Measured from the scan: a 1.5-2 mm wall, outer radius 0.030 at the
# base to 0.031 under the rolled lip (0.035 across) at the rim, 0.069 up; the inner
# floor 0.008 up, over a recessed base.
units: m
category: bowl
mass: 0.012           # kg, a thin plastic cup
friction: 1.0
collision:
  threshold: 0.02     # keeps the thin wall thin
parts:
  container:
    keypoint: [0.0, 0.0, 0.0345]               # centre of the container geometry
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.069]]  # bottom -> top
    faces: rest
    cavity: {floor_z: 0.010, rim_z: 0.066, radius_bottom: 0.024, radius_top: 0.025}
