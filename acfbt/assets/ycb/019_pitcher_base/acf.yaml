# ACF sidecar of YCB 019_pitcher_base (format: acfbt/tasks/objects/sidecar.py). Object
# frame: the scan turned -44.4 deg about z so the handle is on +x, the body's axis on z,
# its base on z = 0; metres. Measured from the scan: body radius 0.054 at the base to 0.062
# at 0.16, 0.242 tall with the lid; the handle's bar 0.095-0.105 from the axis, from 0.10
# to 0.235 up.
units: m
category: mug
transform:
  rotate_deg: [0, 0, -44.4]
  translate: [-0.01302, -0.03317, 0.002822]
mass: 0.18            # kg, a plastic jug
friction: 1.0
parts:
  container:
    keypoint: [0.0, 0.0, 0.121]                # centre of the container geometry
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.242]]  # bottom -> top
    faces: rest
    cavity: closed                              # the lid is part of the scan
  handle:
    keypoint: [0.099, 0.0, 0.165]                     # the middle of the bar
    axis: [[0.105, 0.0, 0.165], [0.062, 0.0, 0.165]]  # outer side of the bar -> body
    faces: {box: [[0.066, -0.025, 0.09], [0.12, 0.025, 0.245]]}
linked: {handle: container, container: handle}
