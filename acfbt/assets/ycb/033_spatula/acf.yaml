# ACF sidecar of YCB 033_spatula (format: acfbt/tasks/objects/sidecar.py). Object frame:
# the scan turned 15.1 deg about z so the handle runs along +x from its tail to the blade,
# xy bounds centred, lowest point on z = 0; metres. Measured from the scan: 31.1 cm long;
# the handle 2-3 cm wide up to x 0.045, rising to the blade's neck 3.3 cm up; the blade
# 8.4 cm wide from x 0.05 to the tip, sloping down 17 deg to the table.
units: m
category: spatula
transform:
  rotate_deg: [0, 0, 15.1]
mass: 0.052           # kg, a plastic spatula
friction: 1.0
parts:
  stir:
    keypoint: [-0.055, -0.0007, 0.0105]                   # the middle of the handle
    axis: [[-0.155, -0.0006, 0.0165], [0.045, -0.0005, 0.028]]  # tail -> neck (head)
    faces: {box: [[-0.16, -0.03, -0.01], [0.047, 0.03, 0.04]]}
  scoop:
    keypoint: [0.10, 0.0, 0.0205]                     # the centre of the blade's top
    axis: [[0.10, 0.0, 0.0205], [0.1029, 0.0, 0.0301]]  # its upward normal (17 deg)
    faces: rest
linked: {stir: scoop, scoop: stir}
