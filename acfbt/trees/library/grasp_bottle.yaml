# Grasp a bottle around its body (paper: Grasp Bottle) and lift it.
name: grasp_bottle
task: ACF-GraspBottle-v1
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
