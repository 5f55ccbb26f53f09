# Pour from a bottle into a mug, then stand the bottle back where it was.
name: pour_bottle_into_mug
task: ACF-PourBottleIntoMug-v1
perception: oracle
include: [common.yaml]
tree:
  sequence:
    - detect: {}
    - select: {category: mug, as: cup}
    - select: {category: bottle, as: pourer}
    - call: robust_grasp
      with: {object: "{pourer}"}
    - call: robust_lift
    # a mug is narrower than a bowl and the stream carries on past the mouth: stop the
    # mouth 4.5 cm short of the cup's centre (the default 1.5 cm overshoots to the far rim)
    - call: robust_pour
      with: {receiver: "{cup}", mouth_lead: 0.045}
    - call: robust_place
    - call: robust_release
    - wait: {seconds: 1.0}
