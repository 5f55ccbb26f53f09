# Grasp a mug by its handle (paper: Grasp Mug) and lift it.
name: grasp_mug
task: ACF-GraspMug-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: mug}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{mug}", part: handle}
    - lift: {height: 0.15}
    - wait: {seconds: 1.5}
