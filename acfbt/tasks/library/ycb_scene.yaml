# The YCB perception split's scenes (acfbt dataset generate --objects ycb --split ycb): the
# YCB mug and spoon anywhere on the table among other YCB objects (the drink serve's bottle
# and bowl among them), all in their own colours. It is no task to solve: its goal only
# asks that the mug stand.
id: ACF-YCB-Scene-v1
description: the YCB mug and spoon among other YCB objects (a perception test split).
scene:
  objects:
    - {ycb: 025_mug, as: mug, region: [[-0.16, -0.23], [0.10, 0.23]]}
    - {ycb: 031_spoon, as: spoon, region: [[-0.16, -0.23], [0.10, 0.23]]}
  distractors:
    uncluttered: [1, 2]
    cluttered: [3, 5]
    ycb: [006_mustard_bottle, 021_bleach_cleanser, 024_bowl, 033_spatula, 048_hammer, 065-d_cups, 065-g_cups]
goal:
  upright: {object: mug}
max_sim_time: 10
