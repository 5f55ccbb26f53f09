# Pour from a mug or a bottle into a bowl (paper: Pour), by the H/R rule.
name: pour
task: ACF-Pour-v1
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
