# ACF sidecar of YCB 031_spoon (format: acfbt/tasks/objects/sidecar.py). Object frame: the
# scan turned -159.8 deg about z so the handle runs along +x from its tail to the bowl,
# xy bounds centred, lowest point on z = 0; metres. Measured from the scan: 19.6 cm long,
# the handle 1.4-1.8 cm wide, arched from the table at its tail to 1.3-1.6 cm up at the
# neck (x 0.03); the bowl 4.2 cm wide from x 0.035 to the tip, its top 2.0 cm up.
units: m
category: spoon
transform:
  rotate_deg: [0, 0, -159.8]
mass: 0.032           # kg, a plastic serving spoon
friction: 1.0
parts:
  stir:
    keypoint: [-0.034, -0.0011, 0.011]                    # the middle of the handle
    axis: [[-0.098, -0.0013, 0.0068], [0.030, -0.0008, 0.0144]]  # tail -> neck (head)
    faces: {box: [[-0.1, -0.03, -0.01], [0.032, 0.03, 0.03]]}
  scoop:
    keypoint: [0.066, 0.0, 0.0195]                # the centre of the bowl's top
    axis: [[0.066, 0.0, 0.0195], [0.066, 0.0, 0.0295]]  # its upward normal
    faces: rest
linked: {stir: scoop, scoop: stir}
