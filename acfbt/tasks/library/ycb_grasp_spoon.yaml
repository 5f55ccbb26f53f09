# Paper task "Grasp Spoon" with YCB objects: grasp the YCB spoon by its handle and lift it.
id: ACF-YCB-GraspSpoon-v1
description: grasp the YCB spoon by its stir part (the handle) and lift it, among YCB objects.
scene:
  objects:
    - {ycb: 031_spoon, as: target}
  distractors: {uncluttered: [1, 2], cluttered: [3, 5], ycb: [006_mustard_bottle, 019_pitcher_base, 021_bleach_cleanser, 024_bowl, 025_mug, 031_spoon, 033_spatula, 048_hammer, 065-d_cups, 065-g_cups]}
goal:
  lifted: {object: target, height: 0.10, hold_s: 1.0}
max_sim_time: 120
