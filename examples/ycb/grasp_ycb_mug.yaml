# Grasp the YCB mug (its repaired scan, acfbt/assets/ycb/025_mug) by its handle and lift it,
# with a YCB bowl beside it: the paper's Grasp Mug on a real object's shape.
name: grasp_ycb_mug
perception: oracle
include: [acfbt:common.yaml]
task:
  id: Grasp-YCBMug-v1
  scene:
    objects:
      - {ycb: 025_mug, as: mug, yaw: {facing_robot: 110}}
      - {ycb: 024_bowl, as: bowl, region: [[-0.20, -0.30], [0.15, 0.30]]}
    distractors: 0
  goal:
    all:
      - lifted: {object: mug, height: 0.10, hold_s: 1.0}
      - held: {object: mug, part: handle}
  max_sim_time: 60
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: mug}
    - call: robust_grasp
      with: {object: "{mug}", part: handle}
    - call: robust_lift
    - wait: {seconds: 1.5}
