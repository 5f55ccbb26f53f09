# Pour from a mug or a bottle into a bowl (paper: Pour), by the H/R rule.
name: pour
task: ACF-Pour-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    - selector:
        - select: {category: mug, as: pourer}
        - select: {category: bottle, as: pourer}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{pourer}"}
    - lift: {height: 0.15}
    - pour: {into: "{receiver}"}
    - place: {}
    - release: {}
    - wait: {seconds: 1.0}
