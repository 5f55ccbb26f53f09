# Grasp a spoon and stir in a mug.
name: stir_mug
task: ACF-StirMug-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: cup}
    - select: {category: spoon, as: spoon}
    - call: robust_grasp
      with: {object: "{spoon}", part: stir, hold: end}
    - call: robust_lift
    - stir: {in: "{cup}", strokes: 3}
    - call: robust_place
    - call: robust_release
