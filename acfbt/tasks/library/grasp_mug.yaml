# Paper task "Grasp Mug": grasp a mug by its handle and lift it.
id: ACF-GraspMug-v1
description: grasp a mug by its handle and lift it.
scene:
  objects:
    - {family: mug, as: target, yaw: {facing_robot: 110}}  # the handle within 110 deg of the robot
  distractors: {uncluttered: [1, 2], cluttered: [3, 5]}    # bottle, bowl, spoon, spatula, hammer
goal:
  lifted: {object: target, height: 0.10, hold_s: 1.0}
max_sim_time: 120
