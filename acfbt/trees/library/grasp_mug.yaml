# Grasp a mug by its handle (paper: Grasp Mug) and lift it.
name: grasp_mug
task: ACF-GraspMug-v1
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
