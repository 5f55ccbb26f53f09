# Paper task "Pour": pour the liquid of a pourer (a mug or a bottle) into a bowl.
id: ACF-Pour-v1
description: pour the liquid of a pourer (a mug or a bottle) into a bowl.
scene:
  objects:
    - {family: [mug, bottle], as: pourer, fill: 48, yaw: {facing_robot: 110}}
    - {family: bowl, as: receiver}
  distractors: {uncluttered: [1, 2], cluttered: [3, 5], families: [spoon, spatula, hammer]}
goal:
  poured: {from: pourer, into: receiver, ratio: 0.7, min_poured: 0.3}
max_sim_time: 120
