# The paper's tree `grasp_bottle.yaml` on its YCB task (ACF-YCB-GraspBottle-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones.
name: ycb_grasp_bottle
task: ACF-YCB-GraspBottle-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: bottle, as: bottle}
    - call: robust_grasp
      with: {object: "{bottle}"}
    - call: robust_lift
    - wait: {seconds: 1.5}
