# Paper task "Stir": grasp a spoon and stir the liquid in a bowl.
id: ACF-Stir-v1
description: grasp a spoon and stir the liquid in a bowl.
scene:
  objects:
    - {family: spoon, as: spoon}
    - {family: bowl, as: receiver, fill: {particles: 32, color: [0.85, 0.5, 0.15]}}
  distractors: {uncluttered: [1, 2], cluttered: [3, 5], families: [bottle, mug, spatula, hammer]}
goal:
  stirred: {in: receiver, with: spoon, reach: 0.02, travel: 0.04, strokes: 1}
max_sim_time: 120
