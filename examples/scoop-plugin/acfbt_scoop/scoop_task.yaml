# Scoop liquid out of a bowl with a spoon (paper: the scoop action), judged by `scooped`.
id: ACF-Scoop-v1
description: grasp a spoon and scoop liquid out of a bowl.
scene:
  objects:
    - {family: spoon, as: spoon}
    - {family: bowl, as: bowl, fill: {particles: 150, color: [0.85, 0.5, 0.15]}}  # about two layers deep
  distractors: {uncluttered: [1, 2], cluttered: [3, 5], families: [bottle, mug, spatula, hammer]}
goal:
  scooped: {from: bowl, with: spoon, min_particles: 1}
max_sim_time: 120
