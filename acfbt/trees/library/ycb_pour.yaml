# The paper's tree `pour.yaml` on its YCB task (ACF-YCB-Pour-v1): the same skills, with scanned
# YCB objects in their own colours instead of procedural ones. The pourer is taken as the
# YCB drink serve and `ycb_grasp_bottle.yaml` take theirs: reachable grasps narrowest seen
# body first (`order: narrowest`; scenario "an oval bottle taken across its diagonal"), from
# 4 cm where no 8 cm pre-grasp is within reach (`pre_distance: [0.08, 0.04]`; scenario "a
# bottle at the table's far corner"), its held box grown over what was seen of it
# (`held_box: seen`; scenario "a bottle carried low past the bowl").
name: ycb_pour
task: ACF-YCB-Pour-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    - selector:
        - select: {category: mug, as: pourer}
        - select: {category: bottle, as: pourer}
    - call: robust_grasp
      with: {object: "{pourer}", order: narrowest, pre_distance: [0.08, 0.04], held_box: seen}
    - call: robust_lift
    - call: robust_pour
      with: {receiver: "{receiver}"}
    - call: robust_place
    - call: robust_release
    - wait: {seconds: 1.0}
