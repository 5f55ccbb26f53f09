# The paper's tree `stir.yaml` on its YCB task (ACF-YCB-Stir-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones.
name: ycb_stir
task: ACF-YCB-Stir-v1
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
