# Paper task "Stir" with YCB objects: grasp the YCB spoon and stir the liquid in the YCB bowl.
id: ACF-YCB-Stir-v1
description: grasp the YCB spoon and stir the liquid in the YCB bowl, among YCB objects.
scene:
  objects:
    - {ycb: 031_spoon, as: spoon}
    - {ycb: 024_bowl, as: receiver, fill: {particles: 32, color: [0.85, 0.5, 0.15]}}
  distractors:
    uncluttered: [1, 2]
    cluttered: [3, 5]
    ycb: [006_mustard_bottle, 019_pitcher_base, 021_bleach_cleanser, 025_mug, 033_spatula, 048_hammer]
goal:
  stirred: {in: receiver, with: spoon, reach: 0.02, travel: 0.04, strokes: 1}
max_sim_time: 120
