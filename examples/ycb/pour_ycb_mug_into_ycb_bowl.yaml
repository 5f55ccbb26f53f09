# Pour from the YCB mug into the YCB bowl (the paper's Pour with both objects real scans:
# acfbt/assets/ycb), by the H/R rule, then put the mug down.
name: pour_ycb_mug_into_ycb_bowl
perception: oracle
include: [acfbt:common.yaml]
task:
  id: Pour-YCBMugIntoYCBBowl-v1
  scene:
    objects:
      - {ycb: 025_mug, as: pourer, fill: 48, yaw: {facing_robot: 110}}
      - {ycb: 024_bowl, as: receiver}
    distractors: 0
  goal:
    poured: {from: pourer, into: receiver, ratio: 0.7, min_poured: 0.3}
  max_sim_time: 120
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    - select: {category: mug, as: pourer}
    - call: robust_grasp
      with: {object: "{pourer}"}
    - call: robust_lift
    - call: robust_pour
      with: {receiver: "{receiver}"}
    - call: robust_place
    - call: robust_release
    - wait: {seconds: 1.0}
