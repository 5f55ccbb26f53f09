# Move a mug by its handle to a given spot on the table and leave it standing there.
id: ACF-PlaceMug-v1
description: grasp a mug by its handle and put it down upright at (0.0, 0.15).
scene:
  objects:
    - {family: mug, as: mug, yaw: {facing_robot: 110}, region: [[-0.14, -0.22], [0.10, -0.02]]}
  distractors: 0                   # the spot must be free: nothing else on the table
goal:
  all:
    - at: {object: mug, position: [0.0, 0.15], tolerance: 0.03}
    - upright: {object: mug, tol_deg: 10}
    - not: {held: {object: mug}}   # let go of it
max_sim_time: 90
