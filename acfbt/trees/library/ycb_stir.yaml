# The paper's tree `stir.yaml` on its YCB task (ACF-YCB-Stir-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones; the
# spoon's held box is grown over what the cameras saw of it (`held_box: seen`), the stir
# keeps its end 1 cm over the table (`tip_clearance`: the scan's scoop keypoint sits 3 cm
# from its end) and turns it head-down with a 2.5 cm berth around the seen points first
# (scenarios "scanned spoon outside its prior box", "scanned spoon's end on the bowl's
# floor"). Its bowl and its spoon are the ones perception is surest of (`rule:
# most_confident`; the task has one of each): a spatula is at times taken for a spoon and
# its flat head for a bowl, both nearer the robot (scenario "a spatula taken for a spoon
# and its head for a bowl").
name: ycb_stir
task: ACF-YCB-Stir-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver, rule: most_confident}
    - select: {category: spoon, as: spoon, rule: most_confident}
    - call: robust_grasp
      with: {object: "{spoon}", part: stir, hold: end, held_box: seen}
    - call: robust_lift
    - stir: {in: "{receiver}", strokes: 3, tip_clearance: 0.01, berths: [0.025, 0.0]}
    - call: robust_place
    - call: robust_release
