# The paper's tree `stir.yaml` on its YCB task (ACF-YCB-Stir-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones; the
# spoon's held box is grown over what the cameras saw of it (`held_box: seen`), the stir
# keeps its end 1 cm over the table (`tip_clearance`: the scan's scoop keypoint sits 3 cm
# from its end) and turns it head-down with a 2.5 cm berth around the seen points first
# (scenarios "scanned spoon outside its prior box", "scanned spoon's end on the bowl's
# floor"). Its bowl is the one perception is surest of (`rule: most_confident`; the task
# has one): a spatula's flat head is at times taken for a bowl nearer the robot (scenario
# "a spatula taken for a spoon and its head for a bowl"). Its spoon is the utensil with a
# scoop seen at most 6 cm across that perception is surest of, whatever it is named: a
# spoon's bowl is narrower than that, the spatula's 8 cm blade is not, and the network at
# times names the spatula a spoon, more surely than the spoon, and the spoon a spatula
# (scenario "a spatula's blade taken for a spoon's bowl"; scenario "a spoon named a
# spatula").
# The depth points see the top of the spoon's arched handle; the pinch closes 5 mm below
# that keypoint, round the handle's middle (`depth: 0.005`; scenario "a lying spoon
# pinched at its seen top").
name: ycb_stir
task: ACF-YCB-Stir-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver, rule: most_confident}
    - select: {affordance: scoop, max_width: 0.06, as: spoon, rule: most_confident}
    - call: robust_grasp
      with: {object: "{spoon}", part: stir, hold: end, held_box: seen, depth: 0.005}
    - call: robust_lift
    - stir: {in: "{receiver}", strokes: 3, tip_clearance: 0.01, berths: [0.025, 0.0]}
    - call: robust_place
    - call: robust_release
