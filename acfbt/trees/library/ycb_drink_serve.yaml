# The paper's tree `drink_serve.yaml` on its YCB task (ACF-YCB-DrinkServe-v1): the same skills,
# with scanned YCB objects in their own colours instead of procedural ones. What differs,
# each a parameter or a subtree a tree author can see:
# - the spoon's held box is grown over what the cameras saw of it (`held_box: seen`), the
#   stir keeps its end 1 cm over the table (`tip_clearance`: the scan's scoop keypoint sits
#   3 cm from its end) and turns it head-down with a 2.5 cm berth around the seen points
#   first (scenarios "scanned spoon outside its prior box", "scanned spoon's end on the
#   bowl's floor"); the spoon is taken by any of its pinches (`hold` left at `any`), not
#   near its tail first (`hold: end`, as `drink_serve.yaml` takes the procedural spoon):
#   pinched 3 cm tailward of the handle's middle, the scan's tapered, rounded handle
#   touches each pad at one corner, and the spoon turned in the pads and twisted out of
#   them as the wrist turned it head-down (scenario "a spoon pinched near its tail twists
#   out as it is turned head-down");
# - where the hand cannot take the mug first, the bottle is poured first (scenario "a mug
#   the hand cannot take first"), after letting go of what the first branch may have left
#   in the world model's hand (scenario "a pourer the hand lost twice");
# - a pourer's reachable grasps are tried narrowest seen body first (`order: narrowest`):
#   the mustard bottle is oval, and across its diagonal it turned in the hand and fell out
#   as the arm swung it toward the bowl (scenario "an oval bottle taken across its
#   diagonal");
# - where no 8 cm pre-grasp of a pourer is within reach, its grasps are tried again from
#   4 cm (`pre_distance: [0.08, 0.04]`): at the table's far corner the arm cannot hold the
#   hand level 8 cm short of the bottle (scenario "a bottle at the table's far corner").
# - a pourer's held box is grown over what the cameras saw of it too (`held_box: seen`): the
#   size prior's square box left the oval bottle's ends out, the planner carried it low past
#   the bowl it had just filled, and it struck the bowl and tipped the pours out (scenario
#   "a bottle carried low past the bowl").
name: ycb_drink_serve
task: ACF-YCB-DrinkServe-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: bowl, as: receiver}
    # the mug, then the bottle; where the hand cannot take the mug (a neighbour beside its
    # handle), the bottle first and then the mug, which the bottle no longer crowds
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
      with: {object: "{spoon}", part: stir, held_box: seen}
    - call: robust_lift
    - stir: {in: "{receiver}", strokes: 3, tip_clearance: 0.01, berths: [0.025, 0.0]}
    - call: put_down
      with: {spots: [grasp_spot, beside]}
subtrees:
  pour_into:
    params: {category: str, receiver: object}
    tree:
      sequence:
        - select: {category: "{category}", as: pourer}
        # an oval bottle across its narrow side (scenario "an oval bottle taken across its
        # diagonal"); at the table's far edge, a 4 cm pre-grasp where no 8 cm one is within
        # reach (scenario "a bottle at the table's far corner"); its held box grown over
        # what was seen of it (scenario "a bottle carried low past the bowl")
        - call: robust_grasp
          with: {object: "{pourer}", order: narrowest, pre_distance: [0.08, 0.04], held_box: seen}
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
                  with: {object: "{pourer}", order: narrowest, pre_distance: [0.08, 0.04], held_box: seen}
                - call: carry_and_pour
                  with: {pourer: "{pourer}", receiver: "{receiver}"}
        - call: put_down
          with: {spots: [clear]}
        - home: {}
  carry_and_pour:
    params: {pourer: object, receiver: object}
    tree:
      guard:
        condition: {holding: {object: "{pourer}"}}
        child:
          sequence:
            - call: robust_lift
            - call: robust_pour
              with: {receiver: "{receiver}"}
  put_down:
    # put the held object down and let go; where it slipped from the hand on the way, there
    # is nothing left to put down (scenario "an object slips from the hand on its way down":
    # `place` fails once the hand is empty, and the pours go on)
    params: {spots: any}
    tree:
      sequence:
        - fallback:
            - call: robust_place
              with: {spots: "{spots}"}
            - inverter: {holding: {}}
        - call: robust_release
