# Grasp a bottle around its body (paper: Grasp Bottle) and lift it.
name: grasp_bottle
task: ACF-GraspBottle-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: bottle, as: bottle}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{bottle}"}
    - lift: {height: 0.15}
    - wait: {seconds: 1.5}
