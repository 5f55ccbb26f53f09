# The paper's tree `pour.yaml` on its YCB task (ACF-YCB-Pour-v1): the same skills and
# parameters, with scanned YCB objects in their own colours instead of procedural ones.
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
      with: {object: "{pourer}"}
    - call: robust_lift
    - call: robust_pour
      with: {receiver: "{receiver}"}
    - call: robust_place
    - call: robust_release
    - wait: {seconds: 1.0}
