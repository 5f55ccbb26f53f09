# The paper's tree `grasp_spoon.yaml` on its YCB task (ACF-YCB-GraspSpoon-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones. Its
# spoon is chosen and pinched as `ycb_stir.yaml` takes it: the utensil with a scoop seen at
# most 6 cm across that perception is surest of, whatever it is named (scenario "a
# spatula's blade taken for a spoon's bowl"; scenario "a spoon named a spatula"), pinched
# 5 mm below its seen keypoint, round the middle of its arched handle (scenario "a lying
# spoon pinched at its seen top").
name: ycb_grasp_spoon
task: ACF-YCB-GraspSpoon-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {affordance: scoop, max_width: 0.06, as: spoon, rule: most_confident}
    - call: robust_grasp
      with: {object: "{spoon}", part: stir, depth: 0.005}
    - call: robust_lift
    - wait: {seconds: 1.5}
