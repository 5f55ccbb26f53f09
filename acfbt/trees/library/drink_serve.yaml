# Serve a drink (paper: Drink serve): pour from a mug and from a bottle into a bowl, then
# stir. The pour_into subtree is called twice with different parameters; each pour ends
# with the arm back home, so the next grasp starts as in the single-action trees. The
# pourer is carried and poured only while the hand holds it: where it slips, the tree lets
# go, finds it again and picks it up before pouring.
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
        - call: pick_up
          with: {pourer: "{pourer}"}
        - fallback:
            # carrying and pouring only while the hand holds the pourer (scenario "a pourer
            # slips from the hand mid-carry")
            - call: carry_and_pour
              with: {pourer: "{pourer}", receiver: "{receiver}"}
            # it slipped (the hand is empty): let go, find it again, pick it up, pour
            - sequence:
                - inverter: {holding: {}}
                - release: {}
                - select: {category: "{category}", as: pourer}
                - call: pick_up
                  with: {pourer: "{pourer}"}
                - call: carry_and_pour
                  with: {pourer: "{pourer}", receiver: "{receiver}"}
        - place: {keep_clear: true}
        - release: {}
        - home: {}
  pick_up:
    params: {pourer: object}
    tree:
      retry:
        times: 3
        child:
          sequence:
            - detect: {}
            - grasp: {object: "{pourer}"}
  carry_and_pour:
    params: {pourer: object, receiver: object}
    tree:
      guard:
        condition: {holding: {object: "{pourer}"}}
        child:
          sequence:
            - lift: {height: 0.15}
            - pour: {into: "{receiver}"}
