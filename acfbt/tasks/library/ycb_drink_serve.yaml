# Paper task "Drink Serve" with YCB objects: pour from the YCB mug and the mustard bottle
# into the YCB bowl, then stir with the YCB spoon.
id: ACF-YCB-DrinkServe-v1
description: serve a drink with YCB objects; pour from the mug and the mustard bottle into the bowl, then stir.
scene:
  objects:
    - {ycb: 025_mug, as: mug, fill: 40, yaw: {facing_robot: 110}, region: [[-0.16, -0.23], [0.10, 0.23]]}
    - {ycb: 006_mustard_bottle, as: bottle, fill: {particles: 40, color: [0.95, 0.85, 0.1]}, region: [[-0.16, -0.23], [0.10, 0.23]]}
    - {ycb: 024_bowl, as: receiver, region: [[-0.16, -0.23], [0.10, 0.23]]}
    # a spoon lying flat is grasped from above: it lies nearer the robot than the cups
    - {ycb: 031_spoon, as: spoon, region: [[-0.13, -0.2], [0.05, 0.2]]}
  distractors: {uncluttered: [0, 1], cluttered: [2, 3], ycb: [033_spatula, 048_hammer]}
goal:
  all:
    - poured: {from: mug, into: receiver}
    - poured: {from: bottle, into: receiver}
    - stirred: {in: receiver, with: spoon}
max_sim_time: 120
# the bowl holds both pours when the spoon stirs it: PhysX's persistent contact manifolds
# between the scanned spoon's slender convex parts and that pile flung particles and bowl
# (scenario "a scanned spoon stirring a bowl of two pours"); a particle the lift or the tilt
# presses into the scanned mug's thin walls is pushed out no faster than 0.3 m/s, instead
# of being flung across the table (scenario "a mug's liquid flung out of its scanned walls")
physics: {pcm: false, particle_max_depenetration_velocity: 0.3}
