# Grasp a spoon and stir in a bowl (paper: Stir).
name: stir
task: ACF-Stir-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    - select: {category: spoon, as: spoon}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{spoon}", part: stir, hold: end}
    - lift: {height: 0.15}
    - stir: {in: "{receiver}", strokes: 3}
    - place: {}
    - release: {}
