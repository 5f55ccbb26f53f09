# Paper task "Grasp Bottle" with YCB objects: grasp the mustard bottle around its body.
id: ACF-YCB-GraspBottle-v1
description: grasp the YCB mustard bottle around its body and lift it, among YCB objects.
scene:
  objects:
    - {ycb: 006_mustard_bottle, as: target}
  distractors: {uncluttered: [1, 2], cluttered: [3, 5], ycb: [006_mustard_bottle, 019_pitcher_base, 021_bleach_cleanser, 024_bowl, 025_mug, 031_spoon, 033_spatula, 048_hammer, 065-d_cups, 065-g_cups]}
goal:
  lifted: {object: target, height: 0.10, hold_s: 1.0}
max_sim_time: 120
