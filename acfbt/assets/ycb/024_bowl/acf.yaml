# ACF sidecar of YCB 024_bowl (format: acfbt/tasks/objects/sidecar.py). Object frame:
# the scan's xy bounds centred on the origin, its lowest point on z = 0 (the default
# transform); metres. Measured from the scan: rim at 0.054, inner floor about 0.005 above
# the base, inner radius 0.048 at z 0.009 widening to 0.072 at the rim.
units: m
category: bowl
mass: 0.147           # kg, the YCB set's figure for the bowl
friction: 1.0
collision:
  threshold: 0.05     # 50 parts; the cavity stays open (acfbt assets check)
parts:
  container:
    keypoint: [0.0, 0.0, 0.027]               # centre of the container geometry
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.054]]  # bottom -> top
    faces: rest
    cavity: {floor_z: 0.006, rim_z: 0.054, radius_bottom: 0.044, radius_top: 0.070}
