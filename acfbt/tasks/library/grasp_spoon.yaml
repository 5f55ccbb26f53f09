# Paper task "Grasp Spoon": grasp a spoon by its stir part (the handle) and lift it.
id: ACF-GraspSpoon-v1
description: grasp a spoon by its stir part (the handle) and lift it.
scene:
  objects:
    - {family: spoon, as: target}
  distractors: {uncluttered: [1, 2], cluttered: [3, 5]}
goal:
  lifted: {object: target, height: 0.10, hold_s: 1.0}
max_sim_time: 120
