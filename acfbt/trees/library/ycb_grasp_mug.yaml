# The paper's tree `grasp_mug.yaml` on its YCB task (ACF-YCB-GraspMug-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones, and
# two rules a tree author can see: the mug taken is one seen with a handle (`affordance:
# handle`): another object (a cup, a spatula's head) is at times taken for a mug seen
# without a handle, and the hand takes a mug by its handle (scenario "a handleless cup
# taken for a mug nearer than the mug"); of those, the one perception is surest of (`rule:
# most_confident`; the task has one mug): a bottle or a bowl is at times seen with a false
# handle beside it, less surely than the mug (scenario "a false handle on a bottle nearer
# than the mug").
name: ycb_grasp_mug
task: ACF-YCB-GraspMug-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: mug, affordance: handle, as: mug, rule: most_confident}
    - call: robust_grasp
      with: {object: "{mug}", part: handle}
    - call: robust_lift
    - wait: {seconds: 1.5}
