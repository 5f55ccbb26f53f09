# Serve a drink (paper: Drink serve): pour from a mug and from a bottle into a bowl, then
# stir. The pour_into subtree is called twice with different parameters; each pour ends
# with the arm back home, so the next grasp starts as in the single-action trees.
name: drink_serve
task: ACF-DrinkServe-v1
perception: oracle
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    - call: pour_into
      with: {category: mug, receiver: "{receiver}"}
    - call: pour_into
      with: {category: bottle, receiver: "{receiver}"}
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
subtrees:
  pour_into:
    params: {category: str, receiver: object}
    tree:
      sequence:
        - select: {category: "{category}", as: pourer}
        - retry:
            times: 3
            child:
              sequence:
                - detect: {}
                - grasp: {object: "{pourer}"}
        - lift: {height: 0.15}
        - pour: {into: "{receiver}"}
        - place: {keep_clear: true}
        - release: {}
        - home: {}
