# Grasp a spoon by its stir part (paper: Grasp Spoon) and lift it.
name: grasp_spoon
task: ACF-GraspSpoon-v1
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
