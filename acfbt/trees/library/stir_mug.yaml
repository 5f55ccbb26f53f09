# Grasp a spoon and stir in a mug.
name: stir_mug
task: ACF-StirMug-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: cup}
    - select: {category: spoon, as: spoon}
    - retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{spoon}", part: stir, hold: end}
    - lift: {height: 0.15}
    - stir: {in: "{cup}", strokes: 3}
    - place: {}
    - release: {}
