# The paper's tree `grasp_mug.yaml` on its YCB task (ACF-YCB-GraspMug-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones.
name: ycb_grasp_mug
task: ACF-YCB-GraspMug-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: mug}
    - call: robust_grasp
      with: {object: "{mug}", part: handle}
    - call: robust_lift
    - wait: {seconds: 1.5}
