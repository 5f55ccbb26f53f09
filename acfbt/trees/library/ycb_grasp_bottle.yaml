# The paper's tree `grasp_bottle.yaml` on its YCB task (ACF-YCB-GraspBottle-v1): the same skills,
# with scanned YCB objects in their own colours instead of procedural ones. What differs,
# each a parameter a tree author can see (the YCB drink serve takes its pourers the same way):
# - the bottle's reachable grasps are tried narrowest seen body first (`order: narrowest`):
#   the mustard bottle is oval and the hand holds it across its narrow side (scenario "an
#   oval bottle taken across its diagonal");
# - where no 8 cm pre-grasp is within reach, its grasps are tried again from 4 cm
#   (`pre_distance: [0.08, 0.04]`; scenario "a bottle at the table's far corner");
# - its held box is grown over what the cameras saw of it (`held_box: seen`): the size
#   prior's square box leaves the oval bottle's ends out (scenario "a bottle carried low
#   past the bowl");
# - a "bottle" the depth points show wider than the open hand every way round is not the
#   bottle (`max_width: 0.08`): the pitcher is at times taken for one, and is the nearer
#   (scenario "a pitcher taken for a bottle nearer than the bottle").
name: ycb_grasp_bottle
task: ACF-YCB-GraspBottle-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: bottle, as: bottle, max_width: 0.08}
    - call: robust_grasp
      with: {object: "{bottle}", order: narrowest, pre_distance: [0.08, 0.04], held_box: seen}
    - call: robust_lift
    - wait: {seconds: 1.5}
