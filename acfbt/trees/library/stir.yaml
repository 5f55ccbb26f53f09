# Grasp a spoon and stir in a bowl (paper: Stir).
name: stir
task: ACF-Stir-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    - select: {category: spoon, as: spoon}
    - call: robust_grasp
      with: {object: "{spoon}", part: stir, hold: end}
    - call: robust_lift
    - stir: {in: "{receiver}", strokes: 3}
    - call: robust_place
    - call: robust_release
