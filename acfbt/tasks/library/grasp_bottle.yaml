# Paper task "Grasp Bottle": grasp a bottle around its body and lift it.
id: ACF-GraspBottle-v1
description: grasp a bottle around its body and lift it.
scene:
  objects:
    - {family: bottle, as: target}
  distractors: {uncluttered: [1, 2], cluttered: [3, 5]}
goal:
  lifted: {object: target, height: 0.10, hold_s: 1.0}
max_sim_time: 120
