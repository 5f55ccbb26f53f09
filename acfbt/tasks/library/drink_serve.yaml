# Paper task "Drink Serve": pour from a mug and from a bottle into a bowl, then stir.
id: ACF-DrinkServe-v1
description: serve a drink; pour from a mug and from a bottle into a bowl, then stir.
scene:
  objects:
    - {family: mug, as: mug, fill: 40, yaw: {facing_robot: 110}, region: [[-0.16, -0.23], [0.10, 0.23]]}
    - {family: bottle, as: bottle, fill: {particles: 40, color: [0.95, 0.85, 0.1]}, region: [[-0.16, -0.23], [0.10, 0.23]]}
    - {family: bowl, as: receiver, region: [[-0.16, -0.23], [0.10, 0.23]]}
    # a spoon lying flat is grasped from above: it lies nearer the robot than the cups
    - {family: spoon, as: spoon, region: [[-0.13, -0.2], [0.05, 0.2]]}
  distractors: {uncluttered: [0, 1], cluttered: [2, 3], families: [spatula, hammer]}
goal:
  all:
    - poured: {from: mug, into: receiver}
    - poured: {from: bottle, into: receiver}
    - stirred: {in: receiver, with: spoon}
max_sim_time: 120
