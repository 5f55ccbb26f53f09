# Serve a drink (paper: Drink serve): pour from a mug and from a bottle into a bowl, then
# stir. The pour_into subtree is called twice with different parameters (the bottle's first
# where the mug cannot be taken); each pour ends
# with the arm back home, so the next grasp starts as in the single-action trees. The
# pourer is carried and poured only while the hand holds it: where it slips, the tree lets
# go, finds it again and picks it up before pouring.
name: drink_serve
task: ACF-DrinkServe-v1
perception: oracle
include: [common.yaml]
# every motion within half the Panda's datasheet accelerations (the library's trees: a
# quarter), its joint velocities up to the datasheet's; every IK query within 30 random
# restarts (a pose with no solution is given up after 30, not 90)
motion: {acceleration_scaling: 0.5, ik_restarts: 30}
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    # the mug, then the bottle; where the hand cannot take the mug (the bottle beside its
    # handle), the bottle first and then the mug, which the bottle no longer crowds
    # (scenario "a mug the hand cannot take first")
    - fallback:
        - sequence:
            - call: pour_into
              with: {category: mug, receiver: "{receiver}"}
            - set: {key: mug_poured, value: true}
            - call: pour_into
              with: {category: bottle, receiver: "{receiver}"}
        - sequence:
            - inverter: {holding: {}}
            # a pourer that slipped from the hand in the first branch is still the world
            # model's held object: let it go first (scenario "a pourer the hand lost twice")
            - release: {back_off: 0}
            - call: pour_into
              with: {category: bottle, receiver: "{receiver}"}
            - fallback:
                - check: {key: mug_poured, exists: true}
                - call: pour_into
                  with: {category: mug, receiver: "{receiver}"}
    - select: {category: spoon, as: spoon}
    - call: robust_grasp
      with: {object: "{spoon}", part: stir, hold: end}
    - call: robust_lift
    - stir: {in: "{receiver}", strokes: 3}
    - call: robust_place
    - call: robust_release
subtrees:
  pour_into:
    params: {category: str, receiver: object}
    tree:
      sequence:
        - select: {category: "{category}", as: pourer}
        - call: robust_grasp
          with: {object: "{pourer}"}
        - fallback:
            # carrying and pouring only while the hand holds the pourer (scenario "a pourer
            # slips from the hand mid-carry")
            - call: carry_and_pour
              with: {pourer: "{pourer}", receiver: "{receiver}"}
            # it slipped (the hand is empty): let go, find it again, pick it up, pour
            - sequence:
                - inverter: {holding: {}}
                - call: robust_release
                - select: {category: "{category}", as: pourer}
                - call: robust_grasp
                  with: {object: "{pourer}"}
                - call: carry_and_pour
                  with: {pourer: "{pourer}", receiver: "{receiver}"}
        # the pour ends 15 cm above the receiver, with nothing above the hand: the carry
        # starts from there, with no lift first
        - call: robust_place
          with: {spots: [clear], lift: 0.0}
        - call: robust_release
        - home: {}
  carry_and_pour:
    params: {pourer: object, receiver: object}
    tree:
      guard:
        condition: {holding: {object: "{pourer}"}}
        child:
          sequence:
            - call: robust_lift
            # tilt and return at the joint limits: on `acfbt bench pour`'s curve the
            # fastest tilt (1.0) spills no more than the slow ones
            - call: robust_pour
              with: {receiver: "{receiver}", tilt_speed: 1.0, return_speed: 1.0}
