# Pour a bottle into a mug (a narrower receiver than the paper's bowl), and stand the
# bottle back up.
id: ACF-PourBottleIntoMug-v1
description: pour the liquid of a bottle into a mug, then put the bottle down upright.
scene:
  objects:
    - {family: bottle, as: pourer, fill: 40}
    - {family: mug, as: cup, yaw: {facing_robot: 110}}
  distractors: {uncluttered: [0, 1], cluttered: [2, 3], families: [spoon, spatula, hammer]}
goal:
  all:
    - poured: {from: pourer, into: cup, ratio: 0.7}
    - upright: {object: pourer, tol_deg: 10}
max_sim_time: 120
