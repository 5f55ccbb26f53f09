# ACF sidecar of YCB 048_hammer (format: acfbt/tasks/objects/sidecar.py). Object frame:
# the scan turned -111.5 deg about z so the handle runs along +x from its tail to the
# head, xy bounds centred, lowest point on z = 0; metres. Measured from the scan: 33 cm
# long; the handle 3.0-3.4 cm wide and 2.6 cm thick up to x 0.105, the head across it
# from there to the end (13 cm across, not square to the handle).
units: m
category: hammer
transform:
  rotate_deg: [0, 0, -111.5]
mass: 0.665           # kg, the YCB set's figure for the hammer
friction: 1.0
parts:
  stir:
    keypoint: [-0.03, -0.0048, 0.0163]                     # the middle of the handle
    axis: [[-0.165, -0.0045, 0.0153], [0.105, -0.0035, 0.0168]]  # tail -> neck (head)
    faces: {box: [[-0.17, -0.03, -0.01], [0.104, 0.02, 0.04]]}
