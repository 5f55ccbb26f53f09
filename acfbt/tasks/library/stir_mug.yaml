# Stir the liquid in a mug with a spoon: a cavity narrower than a bowl's, a handle beside it.
id: ACF-StirMug-v1
description: grasp a spoon and stir the liquid in a mug, three strokes.
scene:
  objects:
    - {family: spoon, as: spoon, region: [[-0.13, -0.2], [0.05, 0.2]]}
    - {family: mug, as: cup, fill: {particles: 16, color: [0.85, 0.5, 0.15]}, yaw: {facing_robot: 110}}
  distractors: {uncluttered: [0, 1], cluttered: [2, 3], families: [bottle, bowl, hammer]}
goal:
  stirred: {in: cup, with: spoon, strokes: 3, reach: 0.02, travel: 0.04}
max_sim_time: 120
