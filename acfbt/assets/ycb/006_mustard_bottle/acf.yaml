# ACF sidecar of YCB 006_mustard_bottle after its repairs (format:
# acfbt/tasks/objects/sidecar.py). Object frame: the scan turned 21.3 deg about z so the
# oval's long side lies on x, xy bounds centred on the origin, its lowest point on z = 0;
# metres. Measured from the scan: an oval body 9.6 cm along x by 5.1-5.7 cm along y (the
# hand closes only across y), its shoulder narrowing from 13 cm up to the 4 cm collar at
# 15.5-16.25 cm.
units: m
category: bottle
transform:
  rotate_deg: [0, 0, 21.3]
mass: 0.10            # kg: the hollowed bottle empty (the YCB set's 0.603 is it full)
friction: 1.0
collision:
  # coacd's default. A 2.5 or 4 mm wall cut at 0.02-0.03 gave 126-203 slender parts, and
  # PhysX's persistent contact manifolds (PCM) gave a finger box 1-3 cm off some of them a
  # 2-4 cm penetration that flung the bottle (scenario test: tests/tasks/test_ycb_scenes.py)
  threshold: 0.05
parts:
  container:
    keypoint: [0.0, 0.0, 0.08125]               # centre of the container geometry
    axis: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.1625]]  # bottom -> top
    faces: rest
    # an elliptical cone inside the convex parts, from the oval body's floor up through
    # the shoulder to the mouth (3.7 by 2.0 cm at the floor)
    cavity: {floor_z: 0.012, rim_z: 0.158, radius_bottom: 0.037, radius_top: 0.012, aspect: 0.55}
