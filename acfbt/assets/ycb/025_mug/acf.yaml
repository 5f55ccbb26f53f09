# ACF sidecar of YCB 025_mug after its repairs (format: acfbt/tasks/objects/sidecar.py).
# Object frame: the cup's axis on z, its base on z = 0, the handle on +x (the scan turned
# 2.67 deg about z); metres. Measured from the scan: outer radius 0.041, inner 0.0397, rim
# at 0.081; the handle's bar spans 0.062-0.070 from the axis at mid-height 0.041.
units: m
category: mug
transform:
  rotate_deg: [0, 0, 2.67]
  translate: [0.021578, -0.016212, 0.00053]
mass: 0.118           # kg, the YCB set's figure for the mug
friction: 1.0
collision:
  threshold: 0.02     # 0.05 gave 65 parts filling 5.9 % of the cavity (thick walls)
parts:
  container:
    keypoint: [0.0, 0.0, 0.0405]              # centre of the container geometry
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.081]]  # bottom -> top
    faces: rest
    # the free inside of the convex parts: they stand up to 2 mm proud of the 1.1 mm wall,
    # and the repaired bottom has a 5 mm fillet (radius 0.034 at the floor)
    cavity: {floor_z: 0.0035, rim_z: 0.079, radius_bottom: 0.034, radius_top: 0.037}
  handle:
    keypoint: [0.066, 0.0, 0.041]                    # the middle of the bar
    axis: [[0.0704, 0.0, 0.041], [0.041, 0.0, 0.041]]  # outer side of the bar -> cup wall
    faces: {box: [[0.0415, -0.012, 0.008], [0.075, 0.012, 0.075]]}
linked: {handle: container, container: handle}
