# ACF sidecar of jug.obj (written by make_jug.py): a mug-like jug, handle on +x.
# Format: acfbt/tasks/objects/sidecar.py. Coordinates: object frame, metres.
units: m
category: mug
transform:
  translate: [0, 0, 0]  # the mesh is already in the object frame (cup axis on z); the default
                        # would centre the xy bounds, handle included, on the origin
mass: 0.20            # kg: near the procedural mugs (about 0.15 kg), light enough for the grip
friction: 1.0
collision:
  threshold: 0.05     # 19 hulls in about 7 s; cavity and handle gap stay open
parts:
  container:
    keypoint: [0.0, 0.0, 0.05]               # centre of the cup
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]]  # bottom -> top
    faces: rest
    cavity: {floor_z: 0.008, rim_z: 0.1, radius_bottom: 0.035, radius_top: 0.035}
  handle:
    keypoint: [0.076, 0.0, 0.055]                  # the middle of the bar
    axis: [[0.082, 0.0, 0.055], [0.04, 0.0, 0.055]]  # outer side of the bar -> cup wall
    faces: {box: [[0.0402, -0.02, 0.0], [0.1, 0.02, 0.1]]}
linked: {handle: container, container: handle}
