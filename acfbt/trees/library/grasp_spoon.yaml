# Grasp a spoon by its stir part (paper: Grasp Spoon) and lift it.
name: grasp_spoon
task: ACF-GraspSpoon-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: spoon, as: spoon}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{spoon}", part: stir}
    - lift: {height: 0.15}
    - wait: {seconds: 1.5}
