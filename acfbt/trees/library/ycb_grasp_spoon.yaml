# The paper's tree `grasp_spoon.yaml` on its YCB task (ACF-YCB-GraspSpoon-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones.
name: ycb_grasp_spoon
task: ACF-YCB-GraspSpoon-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: spoon, as: spoon}
    - call: robust_grasp
      with: {object: "{spoon}", part: stir}
    - call: robust_lift
    - wait: {seconds: 1.5}
