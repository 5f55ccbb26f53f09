# Paper task "Pour" with YCB objects: pour from the YCB mug or the mustard bottle into the
# YCB bowl.
id: ACF-YCB-Pour-v1
description: pour the liquid of the YCB mug or mustard bottle into the YCB bowl.
scene:
  objects:
    - {ycb: [025_mug, 006_mustard_bottle], as: pourer, fill: 48, yaw: {facing_robot: 110}}
    - {ycb: 024_bowl, as: receiver}
  distractors: {uncluttered: [1, 2], cluttered: [3, 5], ycb: [031_spoon, 033_spatula, 048_hammer]}
goal:
  poured: {from: pourer, into: receiver, ratio: 0.7, min_poured: 0.3}
max_sim_time: 120
